# Tests live beside the module they test: tests/unit/<module>/, benchmarks in tests/bench/.

include(GoogleTest)
find_program(FROGGER_PYTHON3_FOR_GUARD NAMES python3 REQUIRED)

# A GoogleTest binary whose every test skipped exits 77 (tests/support/all_skipped_exit.cpp),
# which CTest reports as "Skipped"; the test command's guard (tests/check_skips.py) then fails
# unless the skip message carries a documented marker (tests/support/documented_skip.hpp).
add_library(frogger_test_all_skipped_exit OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/all_skipped_exit.cpp)
target_link_libraries(frogger_test_all_skipped_exit PRIVATE GTest::gtest frogger_warnings)

# frogger_add_test(<name> SOURCES a.cpp ... [LIBS lib ...] [LABELS l ...])
# One ctest entry per binary; every binary sees FROGGER_ASSETS_DIR and FROGGER_SHARED_DIR.
function(frogger_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main frogger_warnings
                        frogger_test_all_skipped_exit)
  target_compile_definitions(${name} PRIVATE FROGGER_SHARED_DIR="${FROGGER_SHARED_DIR}")
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT 600 SKIP_RETURN_CODE 77)
endfunction()

# The skip guard's own test: synthetic CTest output and logs it must accept or reject.
add_test(NAME check_skips_test
         COMMAND ${FROGGER_PYTHON3_FOR_GUARD} ${CMAKE_CURRENT_SOURCE_DIR}/test_check_skips.py)
set_tests_properties(check_skips_test PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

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
