# The C++ client library of the gRPC server (needs proto/), then the `frogger` command line tool.
# PLY / XYZ point-cloud files (no gRPC, no engine): the client library and the command line
# (in-process and remote) both read them.
add_library(frogger_point_cloud_file STATIC lib/src/point_cloud_file.cpp)
target_include_directories(frogger_point_cloud_file
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/lib/include> $<INSTALL_INTERFACE:include>)
target_compile_features(frogger_point_cloud_file PUBLIC cxx_std_20)
target_link_libraries(frogger_point_cloud_file PRIVATE $<BUILD_INTERFACE:frogger_warnings>)
set_target_properties(frogger_point_cloud_file PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(TARGET frogger_proto AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/CMakeLists.txt)
  add_subdirectory(lib)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
