# The public gRPC API (package frogger.v1): generated C++ messages and gRPC stubs as the static
# library frogger_proto. Include as "frogger/v1/frogger.pb.h" / "frogger/v1/frogger.grpc.pb.h".
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

set(frogger_proto_file ${CMAKE_CURRENT_SOURCE_DIR}/frogger/v1/frogger.proto)
set(frogger_proto_out ${CMAKE_CURRENT_BINARY_DIR}/generated)
# google.rpc.Status / BadRequest / RetryInfo, the error details in grpc-status-details-bin
# (minimal wire-compatible copies: Debian ships no C++ googleapis protos, see google/rpc/).
set(frogger_rpc_status_files ${CMAKE_CURRENT_SOURCE_DIR}/google/rpc/status.proto
                             ${CMAKE_CURRENT_SOURCE_DIR}/google/rpc/error_details.proto)
set(frogger_rpc_status_sources
  ${frogger_proto_out}/google/rpc/status.pb.cc
  ${frogger_proto_out}/google/rpc/status.pb.h
  ${frogger_proto_out}/google/rpc/error_details.pb.cc
  ${frogger_proto_out}/google/rpc/error_details.pb.h)
add_custom_command(
  OUTPUT ${frogger_rpc_status_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${frogger_proto_out}
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --cpp_out=${frogger_proto_out}
    ${frogger_rpc_status_files}
  DEPENDS ${frogger_rpc_status_files} protobuf::protoc
  COMMENT "Generating C++ code from google/rpc/status.proto and error_details.proto"
  VERBATIM)
set(frogger_proto_sources
  ${frogger_proto_out}/frogger/v1/frogger.pb.cc
  ${frogger_proto_out}/frogger/v1/frogger.pb.h
  ${frogger_proto_out}/frogger/v1/frogger.grpc.pb.cc
  ${frogger_proto_out}/frogger/v1/frogger.grpc.pb.h)

add_custom_command(
  OUTPUT ${frogger_proto_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${frogger_proto_out}
  COMMAND protobuf::protoc
    --proto_path=${CMAKE_CURRENT_SOURCE_DIR}
    --cpp_out=${frogger_proto_out}
    --grpc_out=${frogger_proto_out}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${frogger_proto_file}
  DEPENDS ${frogger_proto_file} protobuf::protoc gRPC::grpc_cpp_plugin
  COMMENT "Generating C++ and gRPC code from frogger/v1/frogger.proto"
  VERBATIM)

add_library(frogger_proto STATIC ${frogger_proto_sources} ${frogger_rpc_status_sources}
                                 frogger/v1/status_code_name.cc)
# Generated code is not ours to lint: SYSTEM keeps its warnings out of -Werror builds.
target_include_directories(frogger_proto SYSTEM PUBLIC $<BUILD_INTERFACE:${frogger_proto_out}>
                                                        $<INSTALL_INTERFACE:include>)
target_include_directories(frogger_proto PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(frogger_proto PUBLIC protobuf::libprotobuf gRPC::grpc++ PRIVATE absl::status)
set_target_properties(frogger_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The generated headers ship with the C++ client package (client/lib exports the target).
install(FILES ${frogger_proto_out}/frogger/v1/frogger.pb.h ${frogger_proto_out}/frogger/v1/frogger.grpc.pb.h
              ${CMAKE_CURRENT_SOURCE_DIR}/frogger/v1/status_code_name.h
        DESTINATION include/frogger/v1 COMPONENT frogger_client)

# The .proto itself ships with the package, for clients in other languages.
install(FILES ${frogger_proto_file} DESTINATION share/frogger/proto/frogger/v1)
install(FILES ${frogger_rpc_status_files} DESTINATION share/frogger/proto/google/rpc)
