# frogger_sim: the MuJoCo physics check of grasps (scene from our models, squeeze, shaky
# pickup, six-gravity test), offscreen pictures and glTF export. Built only with MuJoCo
# (FROGGER_WITH_MUJOCO); the rest of the engine never depends on it.
add_library(frogger_sim STATIC
  sim_options.cpp
  object_collision.cpp
  sim_scene_spec.cpp
  mjcf_writer.cpp
  sim_scene.cpp
  squeeze.cpp
  base_trajectory.cpp
  grasp_force_qp.cpp
  grasp_controller.cpp
  grasp_simulation.cpp
  grasp_gltf_export.cpp)
target_link_libraries(frogger_sim
  PUBLIC frogger_common frogger_robot frogger_object frogger_metrics mujoco::mujoco
  PRIVATE frogger_warnings assimp::assimp)

# Offscreen pictures: OSMesa (Mesa's software OpenGL) and libpng; left out when either is
# missing (frogger render then says so).
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(OSMESA_LIBRARY OSMesa)
find_package(PNG QUIET)
if(OSMESA_INCLUDE_DIR AND OSMESA_LIBRARY AND PNG_FOUND)
  add_library(frogger_sim_render STATIC offscreen_gl_context.cpp grasp_renderer.cpp)
  target_include_directories(frogger_sim_render SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR})
  target_link_libraries(frogger_sim_render
    PUBLIC frogger_sim
    PRIVATE frogger_warnings ${OSMESA_LIBRARY} PNG::PNG)
else()
  message(STATUS "frogger: OSMesa or libpng not found, grasp pictures (frogger render) disabled")
endif()
