#pragma once
// Reads a measurement stream back: from a raydar dataset folder or from a ROS1 bag (raydar's own or
// a real recording such as the study's Hugin bags). It yields the calibration and then the IMU
// samples and radar scans one at a time in arrival order — what an odometry method would have
// received live — without holding the recording in memory.
//
//   auto src = MeasurementSource::open("run/dataset");          // or "run/dataset/dataset.bag"
//   MeasurementEvent ev;
//   while (src->next(ev)) { if (ev.kind == MeasurementEvent::Kind::imu) use(ev.imu); else use(ev.scan); }
//
// Arrival order: IMU and radar are each read in their own order and merged by arrival; equal
// arrivals give the IMU sample first (the DatasetWriter's tie rule). From a bag, arrival = record
// time and stamp = header stamp; a bag has no t_meas, so t_meas = stamp.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "sim/measurements.hpp"
#include "sim/types.hpp"

namespace raydar {

struct SourceOptions {
  // Bag topics. An empty imu_topic reads radar only.
  std::string radar_topic = "/radar/points";
  std::string imu_topic = "/imu/data";
  std::string odom_topic = "/ground_truth/odom";  // ground_truth() only; absent is fine
  // /radar/points field names: a profile (recording/field_profiles.hpp), then per-quantity renames,
  // e.g. {"doppler": "rdot"}.
  std::string profile = "raydar";
  std::map<std::string, std::string> field_names;
  // Extrinsics: from this calibration.yaml if set (for a bag, a key the file lacks comes from tf),
  // else from the bag's static transforms base_frame → the clouds' / IMU messages' header.frame_id
  // (overridable), read from tf_topics.
  std::optional<std::filesystem::path> calibration_file;
  std::string base_frame = "base_link";
  std::string radar_frame;  // empty: the first cloud's header.frame_id
  std::string imu_frame;    // empty: the first IMU message's header.frame_id
  std::vector<std::string> tf_topics = {"/tf_static", "/tf"};
  // ROS time that becomes t = 0. Unset: the connection header's raydar_time_origin_sec (raydar
  // bags), else the bag's first record time truncated to the second (real recordings).
  std::optional<std::int64_t> time_origin_sec;
  // Dataset folders: also read the PLY truth side channel into RadarScan::truth.
  bool read_truth = true;
};

struct MeasurementEvent {
  enum class Kind { imu, radar };
  Kind kind = Kind::imu;
  ImuSample imu;   // valid when kind == imu
  RadarScan scan;  // valid when kind == radar (its buffers are reused from event to event)
  double arrival() const { return kind == Kind::imu ? imu.arrival : scan.arrival; }
};

class MeasurementSource {
 public:
  // A directory is a dataset folder, a file a ROS1 bag. DataError naming the path (and the file,
  // line, topic or field) when it is neither or is malformed; UsageError on bad options.
  static std::unique_ptr<MeasurementSource> open(const std::filesystem::path& path, const SourceOptions& options = {});

  virtual ~MeasurementSource() = default;
  virtual const Calibration& calibration() const = 0;
  // Fills `event` with the next measurement in arrival order; false at the end.
  virtual bool next(MeasurementEvent& event) = 0;
  // The ground truth, if the recording has one (truth.tum; the bag's odom topic), else empty.
  virtual PoseTrajectory ground_truth() const = 0;
  // "dataset folder DIR" / "ROS1 bag FILE".
  virtual std::string describe() const = 0;
};

// A source made of two streams, each in its own arrival order, merged by arrival (IMU first on
// ties). Folder and bag sources implement the two reads.
class MergedSource : public MeasurementSource {
 public:
  bool next(MeasurementEvent& event) final;

 protected:
  virtual bool read_imu(ImuSample& s) = 0;
  virtual bool read_scan(RadarScan& scan) = 0;

 private:
  ImuSample imu_ahead_;
  RadarScan scan_ahead_;
  bool primed_ = false, imu_valid_ = false, scan_valid_ = false;
};

// calibration.yaml (as DatasetWriter writes it); DataError naming file, line and key.
Calibration read_calibration_yaml(const std::filesystem::path& path);
// The extrinsics a calibration file gives, each optional (a bag's tf supplies the others).
struct PartialCalibration {
  std::optional<Iso3> T_B_radar, T_B_imu;
};
PartialCalibration read_partial_calibration_yaml(const std::filesystem::path& path);

}  // namespace raydar
