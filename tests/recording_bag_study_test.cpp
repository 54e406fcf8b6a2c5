// Reading a recording laid out like the study's mine-and-forest bags: Hugin fields on
// /hugin_raf_1/radar_data, Unix-epoch times, no raydar connection header, the radar's extrinsic as a
// chain on /tf and the IMU's missing. The bag is made by rewriting a raydar bag with python3-rosbag.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/recording_streams.hpp"
#include "sim/error.hpp"

namespace raydar {
namespace {

constexpr std::int64_t kStudyEpochSec = 1'600'000'000;

class StudyLikeBag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synthetic_ = new testing::Synthetic(testing::make_synthetic(0.5, false));
    dir_ = new std::filesystem::path(testing::fresh_dir("study"));
    DatasetOptions o;
    o.files = false;
    o.profile = "hugin";
    {
      DatasetWriter w(*dir_, o, synthetic_->calibration);
      testing::write_synthetic(w, *synthetic_);
      w.finish();
    }
    // Shift to the study's epoch, rename topic and frames, put the radar extrinsic on /tf as
    // base_link → rig (translation) → hugin_raf_1 (rotation), and drop the IMU's.
    const std::string script = R"PY(
import copy, sys, genpy, rosbag
shift = genpy.Duration(int(sys.argv[3]) - 1000000000)
out = rosbag.Bag(sys.argv[2], 'w')
for topic, msg, t in rosbag.Bag(sys.argv[1]).read_messages():
    if topic == '/radar/points':
        msg.header.frame_id = 'hugin_raf_1'; msg.header.stamp += shift
        out.write('/hugin_raf_1/radar_data', msg, t + shift)
    elif topic == '/imu/data':
        msg.header.frame_id = 'imu_link'; msg.header.stamp += shift
        out.write('/imu/data', msg, t + shift)
    elif topic == '/tf_static':
        radar = [tr for tr in msg.transforms if tr.child_frame_id == 'radar'][0]
        rig, sensor = copy.deepcopy(radar), copy.deepcopy(radar)
        rig.child_frame_id = 'rig'
        rig.transform.rotation.x = rig.transform.rotation.y = rig.transform.rotation.z = 0.0
        rig.transform.rotation.w = 1.0
        sensor.header.frame_id = 'rig'; sensor.child_frame_id = 'hugin_raf_1'
        sensor.transform.translation.x = sensor.transform.translation.y = sensor.transform.translation.z = 0.0
        msg.transforms = [sensor, rig]
        for tr in msg.transforms: tr.header.stamp += shift
        out.write('/tf', msg, t + shift)
out.close()
)PY";
    std::ofstream(*dir_ / "convert.py") << script;
    testing::run_command(testing::system_python() + " " + (*dir_ / "convert.py").string() + " " +
                         (*dir_ / "dataset.bag").string() + " " + bag().string() + " " + std::to_string(kStudyEpochSec));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete synthetic_;
  }
  static std::filesystem::path bag() { return *dir_ / "study.bag"; }
  static SourceOptions study_options() {
    SourceOptions o;
    o.radar_topic = "/hugin_raf_1/radar_data";
    o.profile = "hugin";
    return o;
  }
  static testing::Synthetic* synthetic_;
  static std::filesystem::path* dir_;
};
testing::Synthetic* StudyLikeBag::synthetic_ = nullptr;
std::filesystem::path* StudyLikeBag::dir_ = nullptr;

TEST_F(StudyLikeBag, WithoutTheImuExtrinsicTheErrorNamesTheImuFrame) {
  try {
    MeasurementSource::open(bag(), study_options());
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no transform base_link → imu_link (IMU) on /tf"), std::string::npos) << e.what();
  }
}

TEST_F(StudyLikeBag, ReadsWithTheHuginProfileTfChainAndAnImuOnlyCalibrationFile) {
  const Calibration& truth = synthetic_->calibration;
  const auto cal = *dir_ / "imu_only.yaml";
  std::ofstream(cal) << "T_B_imu: {xyz: [0.3, 0.0, 1.1], qxyzw: [0, 0, -0.7071067811865476, 0.7071067811865476]}\n";
  SourceOptions o = study_options();
  o.calibration_file = cal;
  auto src = MeasurementSource::open(bag(), o);
  // Radar from the composed /tf chain, IMU from the file.
  EXPECT_LT((src->calibration().T_B_radar.matrix() - truth.T_B_radar.matrix()).norm(), 1e-12);
  EXPECT_LT((src->calibration().T_B_imu.matrix() - truth.T_B_imu.matrix()).norm(), 1e-12);

  // Time origin: the first record time truncated to the second, here the study epoch exactly.
  const auto order = testing::expected_order(*synthetic_);
  MeasurementEvent ev;
  std::size_t n = 0;
  while (src->next(ev)) {
    ASSERT_LT(n, order.size());
    const auto& want = order[n++];
    ASSERT_EQ(ev.kind == MeasurementEvent::Kind::imu, want.imu);
    if (want.imu) {
      testing::expect_same_time(ev.imu.arrival, synthetic_->imu[want.index].arrival, "imu arrival");
      EXPECT_EQ(ev.imu.gyro_rps, synthetic_->imu[want.index].gyro_rps);
    } else {
      const RadarScan& b = synthetic_->scans[want.index];
      testing::expect_same_time(ev.scan.stamp, b.stamp, "scan stamp");
      testing::expect_same_time(ev.scan.arrival, b.arrival, "scan arrival");
      ASSERT_EQ(ev.scan.points.size(), b.points.size());
      for (std::size_t i = 0; i < b.points.size(); ++i) {
        EXPECT_EQ(ev.scan.points[i].doppler, b.points[i].doppler);
        EXPECT_EQ(ev.scan.points[i].power, b.points[i].power);
        EXPECT_EQ(ev.scan.points[i].snr_db, b.points[i].power) << "Hugin has no SNR field: power stands in";
      }
    }
  }
  EXPECT_EQ(n, order.size());
  EXPECT_TRUE(src->ground_truth().empty()) << "the study's bags have no /ground_truth/odom";
}

TEST_F(StudyLikeBag, ExplicitTimeOriginShiftsEveryTime) {
  SourceOptions o = study_options();
  o.calibration_file = *dir_ / "full.yaml";
  std::ofstream(*o.calibration_file) << "T_B_radar: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 1]}\nT_B_imu: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 1]}\n";
  o.time_origin_sec = kStudyEpochSec - 10;
  auto src = MeasurementSource::open(bag(), o);
  MeasurementEvent ev;
  ASSERT_TRUE(src->next(ev));
  const double first_arrival = testing::expected_order(*synthetic_).front().arrival;
  testing::expect_same_time(ev.arrival(), first_arrival + 10.0, "shifted arrival");
}

}  // namespace
}  // namespace raydar
