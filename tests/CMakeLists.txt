# Tests live beside the module they test: tests/unit/<module>/, benchmarks in tests/bench/.

include(GoogleTest)

# frogger_add_test(<name> SOURCES a.cpp ... [LIBS lib ...] [LABELS l ...])
# One ctest entry per binary; every binary sees FROGGER_ASSETS_DIR and FROGGER_SHARED_DIR.
function(frogger_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main frogger_warnings)
  target_compile_definitions(${name} PRIVATE FROGGER_SHARED_DIR="${FROGGER_SHARED_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600)
endfunction()

file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir IN LISTS unit_dirs)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(FROGGER_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/bench/*)
  foreach(dir IN LISTS bench_dirs)
    if(EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()
