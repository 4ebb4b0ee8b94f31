# Server tests. Unit tests run the server in-process on an ephemeral loopback port with test
# solvers; test_server_binary (label "integration") starts the real frogger-server executable.
if(NOT TARGET frogger_server_core)
  return()
endif()
# Imported targets are directory-scoped: find them here too.
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

# Client stubs for the standard health and reflection services (test-only protos). The
# reflection subset goes only into test_server_binary: in-process tests link gRPC's own
# reflection library, whose descriptors would clash with it.
set(server_test_proto_out ${CMAKE_CURRENT_BINARY_DIR}/generated)
foreach(name health_check reflection_subset)
  set(out ${server_test_proto_out}/${name})
  add_custom_command(
    OUTPUT ${out}.pb.cc ${out}.pb.h ${out}.grpc.pb.cc ${out}.grpc.pb.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${server_test_proto_out}
    COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR}/protos
      --cpp_out=${server_test_proto_out} --grpc_out=${server_test_proto_out}
      --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
      ${CMAKE_CURRENT_SOURCE_DIR}/protos/${name}.proto
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/protos/${name}.proto protobuf::protoc gRPC::grpc_cpp_plugin
    VERBATIM)
  add_library(frogger_test_${name}_proto STATIC ${out}.pb.cc ${out}.grpc.pb.cc)
  target_include_directories(frogger_test_${name}_proto SYSTEM PUBLIC ${server_test_proto_out})
  target_link_libraries(frogger_test_${name}_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
endforeach()

frogger_add_test(test_server_infrastructure
  SOURCES test_content_hash.cpp test_model_cache.cpp test_worker_pool.cpp test_server_config.cpp test_concurrency_limit.cpp
          test_status_code_name.cpp
          test_server_metrics.cpp
  LIBS frogger_server_core
  LABELS unit)

frogger_add_test(test_grasp_service
  SOURCES test_proto_conversions.cpp test_grasp_service.cpp test_fault_isolation.cpp
  LIBS frogger_server_core frogger_test_health_check_proto
  LABELS unit)
target_include_directories(test_grasp_service SYSTEM PRIVATE ${FROGGER_HTTPLIB_INCLUDE_DIR})
target_link_libraries(test_grasp_service PRIVATE ${FROGGER_HTTPLIB_LIBRARY})

frogger_add_test(test_server_binary
  SOURCES test_server_binary.cpp
  LIBS frogger_proto frogger_test_health_check_proto frogger_test_reflection_subset_proto
  LABELS integration)
target_compile_definitions(test_server_binary PRIVATE
  FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>")
add_dependencies(test_server_binary frogger-server)

# A hostile client against the real frogger-server (issue 12): every case must leave the same
# server answering health and a normal Refine.
frogger_add_test(test_adversarial_server
  SOURCES test_adversarial_server.cpp
  LIBS frogger_proto frogger_client frogger_test_health_check_proto
  LABELS integration)
target_compile_definitions(test_adversarial_server PRIVATE
  FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>" FROGGER_ASSETS_DIR="${FROGGER_ASSETS_DIR}")
add_dependencies(test_adversarial_server frogger-server)

frogger_add_test(test_engine_solver
  SOURCES test_engine_solver.cpp
  LIBS frogger_server_core
  LABELS unit)

# The real frogger-server with the engine, through the C++ client library (frogger::Client).
if(TARGET frogger_client)
  frogger_add_test(test_engine_server
    SOURCES test_engine_server.cpp
    LIBS frogger_server_core frogger_client
    LABELS integration)
  target_compile_definitions(test_engine_server PRIVATE
    FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>")
  target_include_directories(test_engine_server SYSTEM PRIVATE ${FROGGER_HTTPLIB_INCLUDE_DIR})
  # channel_config.hpp: the client's replica enumeration, tested directly.
  target_include_directories(test_engine_server PRIVATE ${PROJECT_SOURCE_DIR}/client/lib/src)
  target_link_libraries(test_engine_server PRIVATE ${FROGGER_HTTPLIB_LIBRARY})
  add_dependencies(test_engine_server frogger-server)

  # Render: pictures when engine/sim's offscreen renderer is built, else UNIMPLEMENTED.
  frogger_add_test(test_server_render
    SOURCES test_server_render.cpp
    LIBS frogger_client
    LABELS integration)
  target_compile_definitions(test_server_render PRIVATE
    FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>")
  if(TARGET frogger_sim_render)
    target_compile_definitions(test_server_render PRIVATE FROGGER_WITH_RENDER=1)
  endif()
  add_dependencies(test_server_render frogger-server)

  # Evaluate's physics check against engine/sim in-process (needs MuJoCo).
  if(TARGET frogger_sim)
    frogger_add_test(test_server_simulation
      SOURCES test_server_simulation.cpp
      LIBS frogger_client frogger_sim frogger_robot frogger_object
      LABELS integration)
    target_compile_definitions(test_server_simulation PRIVATE
      FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>")
    add_dependencies(test_server_simulation frogger-server)
  endif()

  # find_package(frogger_client) from an install tree (not under sanitizers: the consumer is a
  # plain build): install the client component into a
  # temporary prefix, then configure and build the example consumer (client_consumer/) against it.
  if(NOT FROGGER_SANITIZE)
  add_test(NAME test_client_package
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${CMAKE_BINARY_DIR}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/client_consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/client_package
      -DGENERATOR=${CMAKE_GENERATOR}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/client_consumer/check_package.cmake)
  set_tests_properties(test_client_package PROPERTIES LABELS integration TIMEOUT 300)
  endif()
endif()

# Serving behaviour (auth in the transport, drain and signals, per-service and overload health,
# google.rpc error details, CANCELLED accounting): the real frogger-server and in-process.
if(TARGET frogger_client)
  frogger_add_test(test_server_serving
    SOURCES test_server_serving.cpp
    LIBS frogger_server_core frogger_client frogger_test_health_check_proto
    LABELS integration)
  target_compile_definitions(test_server_serving PRIVATE
    FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>"
    FROGGER_STREAM_AND_HANG="${CMAKE_CURRENT_SOURCE_DIR}/stream_and_hang.py")
  target_include_directories(test_server_serving SYSTEM PRIVATE ${FROGGER_HTTPLIB_INCLUDE_DIR})
  target_link_libraries(test_server_serving PRIVATE ${FROGGER_HTTPLIB_LIBRARY})
  add_dependencies(test_server_serving frogger-server)
endif()

# The CLI's remote mode (refine/generate/evaluate --server) against the real server.
if(TARGET frogger_client AND TARGET frogger)
  frogger_add_test(test_cli_remote
    SOURCES test_cli_remote.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS integration)
  target_compile_definitions(test_cli_remote PRIVATE
    FROGGER_SERVER_BINARY="$<TARGET_FILE:frogger-server>" FROGGER_CLI_BINARY="$<TARGET_FILE:frogger>"
    FROGGER_ASSETS_DIR="${FROGGER_ASSETS_DIR}")
  target_include_directories(test_cli_remote PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  if(TARGET frogger_sim)
    target_compile_definitions(test_cli_remote PRIVATE FROGGER_WITH_SIM=1)
  endif()
  if(TARGET frogger_sim_render)
    target_compile_definitions(test_cli_remote PRIVATE FROGGER_WITH_RENDER=1)
  endif()
  add_dependencies(test_cli_remote frogger-server frogger)
endif()
