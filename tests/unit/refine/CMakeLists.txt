# Unit tests of engine/refine: options, gradients vs finite differences, end to end with the
# sampler and an independent feasibility check, determinism across thread counts, the edge margin.
find_package(fcl REQUIRED)

frogger_add_test(test_refine
  SOURCES test_refine_options.cpp test_grasp_problem_gradients.cpp test_refine_end_to_end.cpp
          test_refine_determinism.cpp test_edge_margin.cpp
  LIBS frogger_refine fcl LABELS unit)

# Replaces the global operator new to count allocations: keep it in a binary of its own.
frogger_add_test(test_refine_no_allocation
  SOURCES test_refine_no_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cpp
  LIBS frogger_refine LABELS unit)
target_include_directories(test_refine_no_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
# The replaced operators pair malloc with free on purpose; GCC cannot see that across inlining.
target_compile_options(test_refine_no_allocation PRIVATE -Wno-mismatched-new-delete)
