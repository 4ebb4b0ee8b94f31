# The engine: the method without any RPC. One static library per module; frogger_engine
# bundles them. Modules: common (errors, shared types), robot (models + kinematics),
# object (meshes, primitives, SDF), metrics (wrenches, min-weight LP, epsilon, baseline).

add_library(frogger_common INTERFACE)
target_include_directories(frogger_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(frogger_common INTERFACE Eigen3::Eigen)
target_compile_definitions(frogger_common INTERFACE FROGGER_ASSETS_DIR="${FROGGER_ASSETS_DIR}")

set(FROGGER_ENGINE_MODULES robot object metrics collision sampler refine)
add_library(frogger_engine INTERFACE)
foreach(module IN LISTS FROGGER_ENGINE_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
    target_link_libraries(frogger_engine INTERFACE frogger_${module})
  endif()
endforeach()

# Optional, outside frogger_engine: only what asks for frogger_sim depends on MuJoCo.
if(FROGGER_WITH_MUJOCO)
  add_subdirectory(sim)
endif()
