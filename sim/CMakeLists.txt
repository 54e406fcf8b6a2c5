# raydar_sim: the shared plain types (time, poses, measurements), the continuous-time trajectory,
# seeded randomness and the TUM reader/writer. Everything else depends on it; it depends on Eigen only.
raydar_module(raydar_sim ${CMAKE_CURRENT_SOURCE_DIR} Eigen3::Eigen yaml-cpp)
