cmake_minimum_required(VERSION 3.25)
project(raydar VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the user asks otherwise: the simulator and the benchmarks are meant to be fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RAYDAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RAYDAR_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RAYDAR_BUILD_BENCH "Build the Google Benchmark executable raydar_bench" ON)
option(RAYDAR_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only; see .ci/fuzz)" OFF)
# A unity build compiles each library's sources in batches of eight, so the heavy headers (CLI11's
# global validators, nlohmann/json, Eigen, yaml-cpp) are parsed and code-generated once per batch,
# not once per file: the `raydar` target builds in half the CPU time (docs/ARCHITECTURE.md, "Build
# time"). Sources stay self-contained (file-local names in anonymous namespaces must not clash across a
# folder). Developers who rebuild one file at a time may prefer -DRAYDAR_UNITY_BUILD=OFF.
option(RAYDAR_UNITY_BUILD "Compile each library's sources in batches (faster clean builds)" ON)
if(RAYDAR_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(RAYDAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RAYDAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RAYDAR_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Every library gets coverage instrumentation and the sanitizers; the harnesses add the driver.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  # …except numeric kernels no harness steers (the list says which and why; the sanitizers stay).
  add_compile_options(-fsanitize-coverage-ignorelist=${PROJECT_SOURCE_DIR}/tests/fuzz/coverage_ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()
# Instrumented executables carry ~180 MB of code and debug information each: LLVM's lld links one in
# under a second where GNU ld takes ~5 s (docs/ARCHITECTURE.md, "Build time"). .ci/setup installs it.
if(RAYDAR_SANITIZE OR RAYDAR_FUZZ)
  find_program(RAYDAR_LLD ld.lld)
  if(RAYDAR_LLD)
    add_link_options(-fuse-ld=lld)
  endif()
endif()

include(cmake/RaydarDeps.cmake)
include(cmake/RaydarModule.cmake)

# The folders are the layers, bottom up; each library links only the layers below it
# (docs/ARCHITECTURE.md): sim ← worlds, odometry, recording ← sensors, drive ← app.
add_subdirectory(sim)
add_subdirectory(worlds)
add_subdirectory(odometry)
add_subdirectory(recording)
add_subdirectory(sensors)
add_subdirectory(drive)
add_subdirectory(app)
include(cmake/RaydarInstall.cmake)

if(RAYDAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RAYDAR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
