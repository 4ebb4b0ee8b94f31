# Unit tests of engine/refine: options, gradients vs finite differences, end to end with the
# sampler and an independent feasibility check, determinism across thread counts, the edge margin.
find_package(fcl REQUIRED)

# The end-to-end test's independent check (independent_grasp_check.hpp) reads the URDF with
# urdfdom and KDL (kdl_parser), solves its LPs with GLPK and reuses the object tests' brute-force
# mesh oracles (tests/unit/object/test_helpers.cpp).
find_library(FROGGER_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_library(FROGGER_URDFDOM_MODEL_LIBRARY urdfdom_model REQUIRED)
find_library(FROGGER_GLPK_LIBRARY glpk REQUIRED)
find_package(orocos_kdl REQUIRED)
frogger_add_test(test_refine
  SOURCES test_refine_options.cpp test_grasp_problem_gradients.cpp test_refine_end_to_end.cpp
          test_refine_determinism.cpp test_edge_margin.cpp test_torque_reference.cpp test_solve_profile.cpp ${PROJECT_SOURCE_DIR}/tests/unit/object/test_helpers.cpp
  LIBS frogger_refine fcl ${FROGGER_KDL_PARSER_LIBRARY} ${FROGGER_URDFDOM_MODEL_LIBRARY} ${orocos_kdl_LIBRARIES}
       ${FROGGER_GLPK_LIBRARY}
  LABELS unit)
target_include_directories(test_refine PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/object
  ${PROJECT_SOURCE_DIR}/tests/unit/metrics)
target_include_directories(test_refine SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})

# Replaces the global operator new to count allocations: keep it in a binary of its own.
frogger_add_test(test_refine_no_allocation
  SOURCES test_refine_no_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cpp
  LIBS frogger_refine LABELS unit)
target_include_directories(test_refine_no_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# The replaced operators pair malloc with free on purpose; GCC cannot see that across inlining.
target_compile_options(test_refine_no_allocation PRIVATE -Wno-mismatched-new-delete)
