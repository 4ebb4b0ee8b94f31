# The C++ client library of the gRPC server (needs proto/), then the `frogger` command line tool.
if(TARGET frogger_proto AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lib/CMakeLists.txt)
  add_subdirectory(lib)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
