# Benchmarks of engine/metrics (Google Benchmark). Run with --benchmark_repetitions=N
# --benchmark_report_aggregates_only=true for medians.
add_executable(bench_metrics bench_metrics.cpp)
target_include_directories(bench_metrics PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/metrics)
target_link_libraries(bench_metrics PRIVATE frogger_metrics benchmark::benchmark frogger_warnings)
