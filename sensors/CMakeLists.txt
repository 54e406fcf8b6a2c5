# raydar_sensors: the 4D radar (Embree rays, cells, detection, noise), the IMU and the AHRS. Knows
# worlds' meshes and the truth trajectory, not vehicles, recordings or odometry.
raydar_module(raydar_sensors ${CMAKE_CURRENT_SOURCE_DIR} raydar_worlds embree TBB::tbb)
