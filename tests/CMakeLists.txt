# One test executable per module: tests/<module>_*.cpp → test_<module>. Unit tests carry the label
# `unit` (run under the sanitizers too); files named *_e2e_*.cpp are end-to-end tests, label `e2e`.
include(GoogleTest)

function(raydar_test_suite module libs)
  file(GLOB unit CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_*.cpp)
  list(FILTER unit EXCLUDE REGEX "_e2e_")
  file(GLOB e2e CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_e2e_*.cpp)
  if(unit)
    add_executable(test_${module} ${unit})
    target_link_libraries(test_${module} PRIVATE ${libs} GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${module} PRIVATE RAYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               RAYDAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(test_${module} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
  if(e2e AND NOT RAYDAR_SANITIZE)
    add_executable(test_${module}_e2e ${e2e})
    target_link_libraries(test_${module}_e2e PRIVATE ${libs} GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${module}_e2e PRIVATE RAYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               RAYDAR_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(test_${module}_e2e PROPERTIES LABELS e2e DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

raydar_test_suite(sim raydar_sim)
raydar_test_suite(worlds raydar_worlds)
raydar_test_suite(sensors raydar_sensors)
raydar_test_suite(odometry raydar_odometry)
raydar_test_suite(app raydar_app)

if(RAYDAR_BUILD_BENCH)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(raydar_bench ${bench_srcs})
  target_link_libraries(raydar_bench PRIVATE raydar_app benchmark::benchmark)
  target_compile_definitions(raydar_bench PRIVATE RAYDAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(raydar_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
