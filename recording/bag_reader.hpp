#pragma once
// MeasurementSource over a ROS1 bag, through Debian's librosbag_storage. Streams: one rosbag::View
// per topic, each in record-time order, merged by arrival (= record time).
//
// Works on raydar's bags and on real recordings. For the study's mine-and-forest bags (Hugin A3 +
// Xsens MTi-30):
//   SourceOptions o;  o.radar_topic = "/hugin_raf_1/radar_data";  o.profile = "hugin";
//   o.calibration_file = "hugin_calibration.yaml";   // their /tf lacks the IMU
// (docs/DATASET.md, "Reading real recordings").
#include <filesystem>
#include <memory>

#include "recording/dataset_reader.hpp"

namespace raydar {

// True if the file starts with the ROS1 bag magic "#ROSBAG V2.0".
bool is_ros1_bag(const std::filesystem::path& path);

// DataError naming the bag and the topic / field / frame when something the options ask for is not
// there or has the wrong type.
std::unique_ptr<MeasurementSource> open_bag_source(const std::filesystem::path& path, const SourceOptions& options);

}  // namespace raydar
