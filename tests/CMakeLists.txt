# Unit tests: one executable per module, test_<module>, holding every tests/<module>_<unit>_test.cpp of
# that module and linked with that layer's library only (module ∈ sim, worlds, odometry, recording,
# sensors, drive, app; `app` tests link the CLI too). With RAYDAR_UNITY_BUILD its files compile in
# batches like the libraries' (gtest, Eigen and the project headers parsed and code-generated once per
# batch: half the compile time, docs/ARCHITECTURE.md "Build time"), so file-local names must not clash
# within a module; helpers several files need live in tests/support/. Unit tests (label `unit`) also run
# under AddressSanitizer + UBSan. Files named <module>_e2e_<unit>_test.cpp are end-to-end tests: one
# executable each, test_<module>_e2e_<unit> (label `e2e`, normal build only: the sanitizer and fuzzing
# builds do not compile them).
include(GoogleTest)

set(RAYDAR_TEST_LIB_sim raydar_sim)
set(RAYDAR_TEST_LIB_worlds raydar_worlds)
set(RAYDAR_TEST_LIB_sensors raydar_sensors)
set(RAYDAR_TEST_LIB_odometry raydar_odometry)
set(RAYDAR_TEST_LIB_recording raydar_recording)
set(RAYDAR_TEST_LIB_drive raydar_drive)
set(RAYDAR_TEST_LIB_app raydar_cli)

# Runs several e2e tests read (tests/support/e2e_runs.hpp, shared_run): each shipped short scenario
# as it is, made once per ctest invocation by a fixture test before the executables below that read it.
# Order of a parallel ctest (COST, highest first; a fresh build has no timings of its own): the two
# shared runs, then the e2e tests (tens of seconds each), then the unit tests (mostly milliseconds),
# which fill the cores while the last long ones finish instead of leaving one idle.
set(RAYDAR_SHARED_RUN_READERS app_e2e_run app_e2e_study app_e2e_roundtrip)
set(RAYDAR_E2E ON)  # the instrumented builds run the unit label only
if(RAYDAR_SANITIZE OR RAYDAR_FUZZ)
  set(RAYDAR_E2E OFF)
endif()
if(RAYDAR_E2E)
  foreach(run mine_short carpark_short)
    add_test(NAME E2eRun.${run} COMMAND raydar run ${PROJECT_SOURCE_DIR}/scenarios/${run}.yaml
             -o ${PROJECT_BINARY_DIR}/e2e_runs/${run} --force -q)
    set_tests_properties(E2eRun.${run} PROPERTIES LABELS e2e FIXTURES_SETUP e2e_shared_runs COST 1000)
  endforeach()
endif()

file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(unit_modules "")
foreach(src ${test_srcs})
  get_filename_component(file ${src} NAME_WE)
  string(REGEX MATCH "^[a-z]+" module ${file})
  if(NOT DEFINED RAYDAR_TEST_LIB_${module} OR NOT file MATCHES "_test$")
    message(FATAL_ERROR "tests/${file}.cpp: test files are named <module>_<unit>_test.cpp, module one of sim, worlds, odometry, recording, sensors, drive, app")
  endif()
  string(REGEX REPLACE "_test$" "" stem ${file})
  if(stem MATCHES "_e2e_")
    if(RAYDAR_E2E)
      list(APPEND e2e_${stem} ${src})
      list(APPEND e2e_stems ${stem})
    endif()
  else()
    list(APPEND unit_${module} ${src})
    list(APPEND unit_modules ${module})
  endif()
endforeach()
list(REMOVE_DUPLICATES unit_modules)

# One test executable: `name` from `sources`, linked with `module`'s layer; its tests discovered into
# ctest with `label` (and the shared runs' fixture when it reads them).
function(raydar_test_executable name module label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${RAYDAR_TEST_LIB_${module}} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE RAYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             RAYDAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(fixture "")
  string(REGEX REPLACE "^test_" "" stem ${name})
  if(stem IN_LIST RAYDAR_SHARED_RUN_READERS)
    set(fixture FIXTURES_REQUIRED e2e_shared_runs)
  endif()
  set(cost 1)
  if(label STREQUAL "e2e")
    set(cost 100)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ${fixture} COST ${cost} DISCOVERY_TIMEOUT 120)
endfunction()

foreach(module ${unit_modules})
  raydar_test_executable(test_${module} ${module} unit ${unit_${module}})
endforeach()
foreach(stem ${e2e_stems})
  string(REGEX MATCH "^[a-z]+" module ${stem})
  raydar_test_executable(test_${stem} ${module} e2e ${e2e_${stem}})
endforeach()

if(RAYDAR_BUILD_BENCH)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(raydar_bench ${bench_srcs})
  target_link_libraries(raydar_bench PRIVATE raydar_cli benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(raydar_bench PRIVATE RAYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(raydar_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The folders are the layers: no source file includes a layer above its own (docs/ARCHITECTURE.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layers.NoSourceIncludesALayerAboveItsOwn
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(Layers.NoSourceIncludesALayerAboveItsOwn PROPERTIES LABELS unit)
