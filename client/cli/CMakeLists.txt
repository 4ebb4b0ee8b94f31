# The `frogger` command line tool: one source file per subcommand.
# frogger_cli_support: what the subcommands and frogger-bench (tests/bench/table1) share —
# object / robot specs, the paper's two settings, percentiles, JSON records.
add_library(frogger_cli_support STATIC
  grasp_file.cpp
  grasp_setting.cpp
  npy_matrix.cpp
  npz_archive.cpp
  object_spec.cpp
  percentiles.cpp
  robot_spec.cpp
  terminal_progress.cpp
  trial_json.cpp
  worst_violation.cpp)
target_include_directories(frogger_cli_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# .npz candidates: Debian's libminizip-dev (zlib's minizip; no CMake package).
find_path(FROGGER_MINIZIP_INCLUDE_DIR minizip/unzip.h REQUIRED)
find_library(FROGGER_MINIZIP_LIBRARY minizip REQUIRED)
target_include_directories(frogger_cli_support SYSTEM PRIVATE ${FROGGER_MINIZIP_INCLUDE_DIR})
target_link_libraries(frogger_cli_support
  PUBLIC frogger_refine nlohmann_json::nlohmann_json
  PRIVATE frogger_point_cloud_file frogger_warnings ${FROGGER_MINIZIP_LIBRARY})

add_executable(frogger
  main.cpp
  evaluate_command.cpp
  refine_command.cpp
  robots_command.cpp
  usage_error.cpp)
target_link_libraries(frogger PRIVATE frogger_cli_support frogger_robot CLI11::CLI11 frogger_warnings)
# Remote mode (`health`, `--server` of refine/generate/evaluate, `remote-refine`): the gRPC client
# library, when the server API is built.
if(TARGET frogger_client)
  target_sources(frogger PRIVATE health_command.cpp models_command.cpp register_command.cpp remote_connection.cpp
                                 remote_models.cpp remote_refine_command.cpp)
  target_link_libraries(frogger PRIVATE frogger_client)
  target_compile_definitions(frogger PRIVATE FROGGER_REMOTE_MODE=1)
  set_source_files_properties(health_command.cpp models_command.cpp register_command.cpp remote_connection.cpp
                              remote_models.cpp remote_refine_command.cpp
                              PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
# The physics check (`simulate`, `render`), when engine/sim is built (FROGGER_WITH_MUJOCO).
if(TARGET frogger_sim)
  add_library(frogger_cli_sim STATIC sim_support.cpp)
  target_include_directories(frogger_cli_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(frogger_cli_sim PUBLIC frogger_cli_support frogger_sim PRIVATE frogger_warnings)
  target_sources(frogger PRIVATE simulate_command.cpp)
  target_link_libraries(frogger PRIVATE frogger_cli_sim)
  target_compile_definitions(frogger PRIVATE FROGGER_WITH_SIM=1)
  set_source_files_properties(simulate_command.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
  if(TARGET frogger_sim_render)
    target_link_libraries(frogger PRIVATE frogger_sim_render)
    target_compile_definitions(frogger PRIVATE FROGGER_WITH_RENDER=1)
  endif()
endif()
# `render`: in-process with the offscreen renderer, and/or drawn by a server (--server).
if(TARGET frogger_sim_render OR TARGET frogger_client)
  target_sources(frogger PRIVATE render_command.cpp)
  set_source_files_properties(render_command.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
# GCC 12 reports a false -Wnull-dereference inside CLI11's inlined string splitting (a
# middle-end warning that system-header suppression does not catch); only main.cpp parses.
set_source_files_properties(main.cpp refine_command.cpp evaluate_command.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
