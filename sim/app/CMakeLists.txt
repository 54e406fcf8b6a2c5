# raydar_app: scenario config, vehicles (Bullet), the run pipeline, dataset I/O and the CLI verbs.
# It sits on top of every module; the `raydar` executable is a thin main() around it.
raydar_module(raydar_app ${CMAKE_CURRENT_SOURCE_DIR}
  raydar_sim raydar_worlds raydar_sensors raydar_odometry raydar_drive
  PkgConfig::BULLET yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 TBB::tbb raydar_rosbag)
add_executable(raydar ${CMAKE_CURRENT_SOURCE_DIR}/main/raydar_main.cpp)
target_link_libraries(raydar PRIVATE raydar_app)
set_target_properties(raydar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
