# libFuzzer harnesses (FROGGER_BUILD_FUZZERS=ON, clang only). The top-level CMakeLists compiles
# every target of this build with -fsanitize=fuzzer-no-link,address,undefined; the harness
# executables link with -fsanitize=fuzzer. Build only the target frogger_fuzzers: it pulls in
# just the libraries the harnesses reach (frogger_object, frogger_robot, frogger_proto and the
# request conversion below), not the engine's solver, the server or the tests.
# deploy/fuzz.sh builds and runs them; README "Fuzzing" has the longer run.

# The request conversion the service runs before any work, without the rest of the server
# (gRPC service, worker pool, solver): proto_conversions.cpp needs only these libraries.
add_library(frogger_fuzz_conversions STATIC ${PROJECT_SOURCE_DIR}/server/proto_conversions.cpp)
target_include_directories(frogger_fuzz_conversions PUBLIC ${PROJECT_SOURCE_DIR}/server)
target_link_libraries(frogger_fuzz_conversions
  PUBLIC frogger_proto frogger_robot frogger_object frogger_common
  PRIVATE frogger_warnings)

function(frogger_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} frogger_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/engine)
  add_dependencies(frogger_fuzzers ${name})
endfunction()

add_custom_target(frogger_fuzzers)
frogger_add_fuzzer(frogger_fuzz_mesh_loader SOURCES fuzz_mesh_loader.cpp
  LIBS frogger_object frogger_robot)
frogger_add_fuzzer(frogger_fuzz_robot_model SOURCES fuzz_robot_model.cpp LIBS frogger_robot)
frogger_add_fuzzer(frogger_fuzz_requests SOURCES fuzz_requests.cpp LIBS frogger_fuzz_conversions)

# Regenerates corpus/requests (not run by the fuzz stage; the corpus is checked in).
add_executable(frogger_fuzz_make_request_seeds make_request_seeds.cpp)
target_link_libraries(frogger_fuzz_make_request_seeds PRIVATE frogger_proto frogger_warnings)
