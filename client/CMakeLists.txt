# The `frogger` command line tool (in-process today; a remote mode comes with the server).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
