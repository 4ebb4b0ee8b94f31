# frogger-paper-trials: the FRoGGeR authors' own Table I grasps (../shared/reference/paper_trials)
# through our validator and, with MuJoCo, our shaky pickup: the calibration of our fingertip model
# and of our pickup against theirs. A command line program like frogger-bench.
if(NOT TARGET frogger_cli_support)
  return()
endif()
add_executable(frogger-paper-trials paper_trials_bench.cpp paper_trials.cpp)
target_link_libraries(frogger-paper-trials PRIVATE frogger_cli_support CLI11::CLI11 frogger_warnings)
target_compile_definitions(frogger-paper-trials PRIVATE FROGGER_SHARED_DIR="${FROGGER_SHARED_DIR}")
# Same GCC 12 false positive inside CLI11's inlined parsing as client/cli/main.cpp.
set_source_files_properties(paper_trials_bench.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
if(TARGET frogger_cli_sim)
  target_link_libraries(frogger-paper-trials PRIVATE frogger_cli_sim)
  target_compile_definitions(frogger-paper-trials PRIVATE FROGGER_WITH_SIM=1)
endif()
