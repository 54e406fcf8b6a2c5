# raydar_recording: the measurement stream to and from disk — dataset folders (CSV, PLY, TUM,
# calibration.yaml), ROS1 bags (Debian's librosbag-storage) and the PointCloud2 field profiles of
# real recordings. It knows only the measurement types of raydar_sim.
raydar_module(raydar_recording ${CMAKE_CURRENT_SOURCE_DIR} raydar_sim yaml-cpp raydar_rosbag)
