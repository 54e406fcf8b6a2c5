# raydar_drive: vehicle presets, the route-following driver and Bullet dynamics; produces the run's
# ground-truth Trajectory. Knows worlds (it drives on their mesh), not sensors or odometry.
raydar_module(raydar_drive ${CMAKE_CURRENT_SOURCE_DIR} raydar_worlds PkgConfig::BULLET)
