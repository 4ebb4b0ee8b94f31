cmake_minimum_required(VERSION 3.22)
project(frogger VERSION 0.1.0 LANGUAGES C CXX)

# FRoGGeR grasp refinement: engine library, gRPC server, clients, tests and benchmarks.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(FROGGER_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(FROGGER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FROGGER_BUILD_TESTS "Build the unit and integration tests" ON)
option(FROGGER_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
# libFuzzer harnesses (tests/fuzz), clang only: a build of its own (deploy/fuzz.sh uses
# build/fuzz with the tests and benchmarks off), every target instrumented for coverage and
# checked by ASan + UBSan; build the target frogger_fuzzers.
option(FROGGER_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; instruments every target)" OFF)

# Warnings apply to our own targets only (third-party headers come in as SYSTEM includes).
add_library(frogger_warnings INTERFACE)
target_compile_options(frogger_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual -Wnull-dereference
  $<$<BOOL:${FROGGER_WERROR}>:-Werror>)

if(FROGGER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FROGGER_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FROGGER_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # _GLIBCXX_ASSERTIONS: bounds-checked operator[] of the standard containers (header-only,
  # ABI-compatible with the gcc-built libraries we link).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()

# Eigen's vectorized kernels are the hot path of every solve; tune for the build machine
# unless a portable binary is wanted (the Docker image turns this off).
option(FROGGER_NATIVE "Compile with -march=native" OFF)
if(FROGGER_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# MuJoCo (Debian's libmujoco-dev) is optional: without it the physics check of grasps
# (engine/sim, `frogger simulate|render`, the bench's pick-success columns) is left out.
find_package(mujoco QUIET)
option(FROGGER_WITH_MUJOCO "Build the MuJoCo physics check and renderer (engine/sim)" ${mujoco_FOUND})
if(FROGGER_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
endif()

set(FROGGER_ASSETS_DIR "${PROJECT_SOURCE_DIR}/assets")
# ../shared is optional: tests that use it skip when it is absent.
set(FROGGER_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared")

add_subdirectory(engine)
# The gRPC API and server (proto/ and server/ bring their own CMakeLists when present).
foreach(dir proto server)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(client)

if(FROGGER_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(FROGGER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
