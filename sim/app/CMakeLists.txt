# raydar_app: scenario config, vehicles (Bullet), the run pipeline, dataset I/O and the CLI verbs.
# It sits on top of every module; the `raydar` executable is a thin main() around it.
raydar_module(raydar_app ${CMAKE_CURRENT_SOURCE_DIR}
  raydar_sim raydar_worlds raydar_sensors raydar_odometry raydar_drive
  PkgConfig::BULLET yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 TBB::tbb raydar_rosbag)
add_executable(raydar ${CMAKE_CURRENT_SOURCE_DIR}/main/raydar_main.cpp)
target_link_libraries(raydar PRIVATE raydar_app)
set_target_properties(raydar PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The plot scripts travel with the binary: copied into the build tree (and installed), their path
# compiled in; $RAYDAR_PLOT_SCRIPT still overrides it.
foreach(script report.py sweep_plots.py plot_drive.py)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/plots/${script} ${PROJECT_BINARY_DIR}/share/raydar/${script} COPYONLY)
endforeach()
target_compile_definitions(raydar_app PRIVATE RAYDAR_PLOT_SCRIPT_PATH="${PROJECT_BINARY_DIR}/share/raydar/report.py")
install(TARGETS raydar RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/plots/ DESTINATION share/raydar FILES_MATCHING PATTERN "*.py")
