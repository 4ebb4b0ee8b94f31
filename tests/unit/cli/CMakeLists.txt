# Tests of the `frogger` CLI subcommands and of frogger-bench.
if(NOT TARGET frogger_cli_support)
  return()
endif()

# The helpers, with an oracle each; frogger-bench's object set and statistics are compiled in
# from tests/bench/table1 (no library there: benchmarks may be switched off).
set(table1_dir ${PROJECT_SOURCE_DIR}/tests/bench/table1)
frogger_add_test(test_cli_support
  SOURCES test_percentiles.cpp test_object_spec.cpp test_worst_violation.cpp test_table1_statistics.cpp
          test_bench_objects.cpp test_point_cloud_file.cpp ${table1_dir}/bench_objects.cpp
          ${table1_dir}/table1_statistics.cpp
  LIBS frogger_cli_support frogger_point_cloud_file
  LABELS unit)
target_include_directories(test_cli_support PRIVATE ${table1_dir})

frogger_add_test(test_npy_matrix
  SOURCES test_npy_matrix.cpp
  LIBS frogger_cli_support
  LABELS unit)

# End to end: runs the real executables on builtin objects.
frogger_add_test(test_cli_end_to_end
  SOURCES test_cli_end_to_end.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS integration)
target_compile_definitions(test_cli_end_to_end PRIVATE FROGGER_CLI_BINARY="$<TARGET_FILE:frogger>")
target_include_directories(test_cli_end_to_end PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(test_cli_end_to_end frogger)
if(FROGGER_BUILD_BENCHMARKS)
  target_compile_definitions(test_cli_end_to_end PRIVATE
    FROGGER_BENCH_BINARY="$<TARGET_FILE:frogger-bench>")
  add_dependencies(test_cli_end_to_end frogger-bench)
  if(TARGET frogger_cli_sim)
    target_compile_definitions(test_cli_end_to_end PRIVATE FROGGER_BENCH_WITH_SIM=1)
  endif()
endif()
