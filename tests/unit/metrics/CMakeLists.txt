# Unit tests of engine/metrics. GLPK (no CMake package) is the independent LP oracle.
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
find_library(GLPK_LIBRARY glpk REQUIRED)

frogger_add_test(test_metrics_wrench_matrix SOURCES test_wrench_matrix.cpp
  LIBS frogger_metrics LABELS unit)

frogger_add_test(test_metrics_min_weight_lp SOURCES test_min_weight_lp.cpp
  LIBS frogger_metrics LABELS unit)
target_include_directories(test_metrics_min_weight_lp SYSTEM PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(test_metrics_min_weight_lp PRIVATE ${GLPK_LIBRARY})

frogger_add_test(test_metrics_ferrari_canny SOURCES test_ferrari_canny.cpp
  LIBS frogger_metrics LABELS unit)

frogger_add_test(test_metrics_force_closure_residual SOURCES test_force_closure_residual.cpp
  LIBS frogger_metrics LABELS unit)

# Replaces the global operator new to count allocations: keep it in a binary of its own.
frogger_add_test(test_metrics_lp_no_allocation
  SOURCES test_lp_no_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/support/counting_allocator.cpp
  LIBS frogger_metrics LABELS unit)
target_include_directories(test_metrics_lp_no_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_options(test_metrics_lp_no_allocation PRIVATE -Wno-mismatched-new-delete)
