# Python stubs of the frogger.v1 API for the frogger_client package, generated at build time
# with Debian's protoc and grpc_python_plugin (so they always match proto/ and the local protoc):
#   <build>/client/python/generated/frogger/v1/frogger_pb2.py, frogger_pb2_grpc.py
# Use the client with PYTHONPATH=<build>/client/python/generated:<source>/client/python.
set_property(GLOBAL PROPERTY FROGGER_PYTHON_CLIENT_SEEN TRUE)
find_package(Protobuf QUIET)
find_program(FROGGER_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(NOT TARGET protobuf::protoc OR NOT FROGGER_GRPC_PYTHON_PLUGIN)
  message(STATUS "frogger_python_stubs: protoc or grpc_python_plugin (protobuf-compiler-grpc) "
                 "missing; the Python client stubs are not generated")
  return()
endif()

set(frogger_python_proto ${PROJECT_SOURCE_DIR}/proto/frogger/v1/frogger.proto)
set(FROGGER_PYTHON_STUBS_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(frogger_python_stubs
  ${FROGGER_PYTHON_STUBS_DIR}/frogger/v1/frogger_pb2.py
  ${FROGGER_PYTHON_STUBS_DIR}/frogger/v1/frogger_pb2_grpc.py)

add_custom_command(
  OUTPUT ${frogger_python_stubs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FROGGER_PYTHON_STUBS_DIR}
  COMMAND protobuf::protoc
    --proto_path=${PROJECT_SOURCE_DIR}/proto
    --python_out=${FROGGER_PYTHON_STUBS_DIR}
    --grpc_python_out=${FROGGER_PYTHON_STUBS_DIR}
    --plugin=protoc-gen-grpc_python=${FROGGER_GRPC_PYTHON_PLUGIN}
    ${frogger_python_proto}
  DEPENDS ${frogger_python_proto}
  COMMENT "Generating Python messages and gRPC stubs from frogger/v1/frogger.proto"
  VERBATIM)
add_custom_target(frogger_python_stubs ALL DEPENDS ${frogger_python_stubs})
set_property(GLOBAL PROPERTY FROGGER_PYTHON_STUBS_DIR ${FROGGER_PYTHON_STUBS_DIR})
