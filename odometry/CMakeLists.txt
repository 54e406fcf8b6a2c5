# raydar_odometry: ego-velocity, IMU+Doppler, EKF variants, ICP, APDGICP, NDT, trajectory metrics.
# It knows only the measurement types of raydar_sim (DESIGN.md: odometry never sees worlds or truth).
raydar_module(raydar_odometry ${CMAKE_CURRENT_SOURCE_DIR} raydar_sim TBB::tbb)
target_include_directories(raydar_odometry PUBLIC ${NANOFLANN_INCLUDE_DIR})
