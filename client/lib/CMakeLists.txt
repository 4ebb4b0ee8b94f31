# frogger_client: the C++ client library of the grasp server, installed as the CMake package
# frogger_client (find_package(frogger_client) → frogger::frogger_client). It depends on the
# generated API (frogger_proto), gRPC and tinyxml2 (the URDF's mesh references) only, not on
# the engine. Install only the client:
#   cmake --install <build> --component frogger_client --prefix <prefix>
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(tinyxml2 REQUIRED)

# The health check's two messages (proto/frogger/client/health_wire.proto: the upstream
# numbers in a private package), compiled into the library.
set(frogger_health_wire_proto ${CMAKE_CURRENT_SOURCE_DIR}/proto/frogger/client/health_wire.proto)
set(frogger_health_wire_out ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(frogger_health_wire_sources ${frogger_health_wire_out}/frogger/client/health_wire.pb.cc
                                ${frogger_health_wire_out}/frogger/client/health_wire.pb.h)
add_custom_command(
  OUTPUT ${frogger_health_wire_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${frogger_health_wire_out}
  COMMAND protobuf::protoc --proto_path=${CMAKE_CURRENT_SOURCE_DIR}/proto --cpp_out=${frogger_health_wire_out}
          ${frogger_health_wire_proto}
  DEPENDS ${frogger_health_wire_proto} protobuf::protoc
  COMMENT "Generating C++ code from frogger/client/health_wire.proto"
  VERBATIM)

add_library(frogger_client STATIC
  src/client.cpp
  src/client_error.cpp
  src/channel_config.cpp
  src/health_probe.cpp
  ${frogger_health_wire_sources})
add_library(frogger::frogger_client ALIAS frogger_client)
target_include_directories(frogger_client
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(frogger_client SYSTEM PRIVATE ${frogger_health_wire_out})
target_compile_features(frogger_client PUBLIC cxx_std_20)
target_link_libraries(frogger_client PUBLIC frogger_proto frogger_point_cloud_file gRPC::grpc++ Threads::Threads
                                     PRIVATE tinyxml2::tinyxml2 $<BUILD_INTERFACE:frogger_warnings>)
set_target_properties(frogger_client PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS frogger_client frogger_proto frogger_point_cloud_file EXPORT frogger_client_targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT frogger_client
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT frogger_client)
install(DIRECTORY include/frogger/client DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/frogger
        COMPONENT frogger_client)
install(EXPORT frogger_client_targets NAMESPACE frogger::
        FILE frogger_clientTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frogger_client COMPONENT frogger_client)
configure_package_config_file(frogger_clientConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/frogger_clientConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frogger_client)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/frogger_clientConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/frogger_clientConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/frogger_clientConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/frogger_client COMPONENT frogger_client)
