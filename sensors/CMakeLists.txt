# raydar_sensors: radar (Embree), IMU + AHRS, preview renders (OSMesa). Knows worlds' meshes, not vehicles.
raydar_module(raydar_sensors ${CMAKE_CURRENT_SOURCE_DIR} raydar_worlds embree TBB::tbb PkgConfig::OSMESA PNG::PNG)
