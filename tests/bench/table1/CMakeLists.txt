# frogger-bench: Table I of the FRoGGeR paper (converged %, eps, m*l*, time per solve, solves,
# total time) over an object set. A command line program, not a Google Benchmark binary: one
# run takes minutes and reports distributions, not a per-iteration time.
if(NOT TARGET frogger_cli_support)
  return()
endif()
add_executable(frogger-bench
  frogger_bench.cpp
  bench_objects.cpp
  table1_statistics.cpp)
target_link_libraries(frogger-bench PRIVATE frogger_cli_support CLI11::CLI11 frogger_warnings)
# Same GCC 12 false positive inside CLI11's inlined parsing as client/cli/main.cpp.
set_source_files_properties(frogger_bench.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
# Pick success (--simulate) and pictures (--render) when engine/sim is built.
if(TARGET frogger_cli_sim)
  target_link_libraries(frogger-bench PRIVATE frogger_cli_sim)
  target_compile_definitions(frogger-bench PRIVATE FROGGER_WITH_SIM=1)
  if(TARGET frogger_sim_render)
    target_link_libraries(frogger-bench PRIVATE frogger_sim_render)
    target_compile_definitions(frogger-bench PRIVATE FROGGER_WITH_RENDER=1)
  endif()
endif()
