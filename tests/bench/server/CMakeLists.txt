# bench_server_load: the C++ client against frogger-server on loopback (see the file's header).
if(NOT TARGET frogger_client OR NOT TARGET frogger-server)
  return()
endif()
add_executable(bench_server_load bench_server_load.cpp)
target_include_directories(bench_server_load PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/server)
target_link_libraries(bench_server_load PRIVATE frogger_server_core frogger_client frogger_warnings)
target_compile_definitions(bench_server_load PRIVATE
  FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>")
add_dependencies(bench_server_load frogger-server)

add_executable(bench_object_memory bench_object_memory.cpp)
target_link_libraries(bench_object_memory PRIVATE frogger_server_core frogger_warnings)
target_compile_definitions(bench_object_memory PRIVATE FROGGER_SHARED_DIR="${FROGGER_SHARED_DIR}")
