# Tests of engine/sim (MuJoCo): the scene against our kinematics for every builtin robot, and
# the physics check on grasps from the refiner. Only built with MuJoCo.
if(NOT TARGET frogger_sim)
  return()
endif()

frogger_add_test(test_sim_scene
  SOURCES test_sim_scene.cpp test_object_collision.cpp
  LIBS frogger_sim frogger_refine
  LABELS unit)

frogger_add_test(test_grasp_gltf_export
  SOURCES test_grasp_gltf_export.cpp
  LIBS frogger_sim assimp::assimp
  LABELS unit)

frogger_add_test(test_base_trajectory
  SOURCES test_base_trajectory.cpp
  LIBS frogger_sim
  LABELS unit)

frogger_add_test(test_grasp_force_qp
  SOURCES test_grasp_force_qp.cpp
  LIBS frogger_sim NLopt::nlopt
  LABELS unit)

frogger_add_test(test_grasp_controller_allocation
  SOURCES test_grasp_controller_allocation.cpp
  LIBS frogger_sim
  LABELS unit)

frogger_add_test(test_grasp_controller_feedforward
  SOURCES test_grasp_controller_feedforward.cpp
  LIBS frogger_sim
  LABELS unit)

frogger_add_test(test_grasp_simulation
  SOURCES test_grasp_simulation.cpp
  LIBS frogger_sim frogger_refine
  LABELS unit)

if(TARGET frogger_sim_render)
  frogger_add_test(test_grasp_renderer
    SOURCES test_grasp_renderer.cpp
    LIBS frogger_sim_render
    LABELS unit)
endif()

# The `frogger simulate` / `frogger render` commands, on the real executable.
if(TARGET frogger_sim_render AND TARGET frogger)
  frogger_add_test(test_sim_cli SOURCES test_sim_cli.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen LABELS integration)
  target_compile_definitions(test_sim_cli PRIVATE FROGGER_CLI_BINARY="$<TARGET_FILE:frogger>")
  add_dependencies(test_sim_cli frogger)
endif()
