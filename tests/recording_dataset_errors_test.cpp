// Bad input to the dataset readers: a DataError (or UsageError for bad options) that names the
// file, line, topic, field or frame.
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/recording_streams.hpp"
#include "recording/field_profiles.hpp"
#include "sim/error.hpp"

namespace raydar {
namespace {

class DatasetErrors : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(testing::fresh_dir("errors"));
    const auto s = testing::make_synthetic(0.3);
    DatasetWriter w(*dir_, DatasetOptions{}, s.calibration);
    testing::write_synthetic(w, s);
    w.finish();
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  // A copy of the dataset folder to damage.
  static std::filesystem::path copy(const std::string& name) {
    const auto to = testing::fresh_dir("errors_" + name);
    std::filesystem::copy(*dir_, to, std::filesystem::copy_options::recursive);
    return to;
  }
  static void replace_line(const std::filesystem::path& file, int line_no, const std::string& text) {
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    lines.at(line_no - 1) = text;
    std::ofstream out(file);
    for (const auto& l : lines) out << l << "\n";
  }
  static std::filesystem::path* dir_;
};
std::filesystem::path* DatasetErrors::dir_ = nullptr;

// Opens and drains `path`; returns the DataError's message ("" if none was thrown).
std::string data_error(const std::filesystem::path& path, const SourceOptions& options = {}) {
  try {
    auto src = MeasurementSource::open(path, options);
    MeasurementEvent ev;
    while (src->next(ev)) {
    }
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_MENTIONS(message, part) \
  EXPECT_NE((message).find(part), std::string::npos) << "message: '" << (message) << "' lacks '" << (part) << "'"

TEST_F(DatasetErrors, MissingPathNamesThePath) {
  const std::string e = data_error("/nonexistent/raydar/run");
  EXPECT_MENTIONS(e, "/nonexistent/raydar/run");
  EXPECT_MENTIONS(e, "no such dataset folder or bag");
}

TEST_F(DatasetErrors, FileThatIsNotABagSaysSo) {
  const auto f = *dir_ / "truth.tum";
  const std::string e = data_error(f);
  EXPECT_MENTIONS(e, f.string());
  EXPECT_MENTIONS(e, "not a ROS1 bag");
}

TEST_F(DatasetErrors, TruncatedBagIsADataError) {
  const auto d = copy("truncated");
  std::filesystem::resize_file(d / "dataset.bag", 600);
  const std::string e = data_error(d / "dataset.bag");
  EXPECT_MENTIONS(e, "dataset.bag");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, FolderWithoutImuCsvNamesTheFile) {
  const auto d = copy("noimu");
  std::filesystem::remove(d / "imu.csv");
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, (d / "imu.csv").string());
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, EmptyFolderNamesTheCalibrationFile) {
  const auto d = testing::fresh_dir("errors_empty");
  std::filesystem::create_directories(d);
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, (d / "calibration.yaml").string());
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, MalformedImuRowNamesFileLineAndColumn) {
  const auto d = copy("badimu");
  replace_line(d / "imu.csv", 4, "0.0075,0.0076,0.01,abc,0,0,0,0,9.8,nan,nan,nan,nan");
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, (d / "imu.csv").string() + ":4: column 4: 'abc' is not a number");
  replace_line(d / "imu.csv", 4, "0.0075,0.0076");
  EXPECT_MENTIONS(data_error(d), "imu.csv:4: expected 13 columns, got 2");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, PointCountMismatchNamesThePly) {
  const auto d = copy("badcount");
  replace_line(d / "radar" / "scans.csv", 2, "100,0.010000000,-0.005000000,0.110000000,999");
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, "000100.ply");
  EXPECT_MENTIONS(e, "999");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, TruncatedPlyNamesThePly) {
  const auto d = copy("badply");
  const auto ply = d / "radar" / "000101.ply";
  std::filesystem::resize_file(ply, std::filesystem::file_size(ply) - 10);
  const std::string e = data_error(d);
  EXPECT_MENTIONS(e, "000101.ply");
  EXPECT_MENTIONS(e, "shorter than");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, CalibrationWithoutImuExtrinsicNamesTheKey) {
  const auto d = copy("badcal");
  std::ofstream(d / "calibration.yaml") << "T_B_radar: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 1]}\n";
  EXPECT_MENTIONS(data_error(d), "missing key 'T_B_imu'");
  std::ofstream(d / "calibration.yaml") << "T_B_radar: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 2]}\nT_B_imu: {xyz: [0, 0, 0], qxyzw: [0, 0, 0, 1]}\n";
  EXPECT_MENTIONS(data_error(d), "calibration.yaml:1: T_B_radar: quaternion norm");
  std::filesystem::remove_all(d);
}

TEST_F(DatasetErrors, MissingTopicNamesTheTopicAndListsThePresentOnes) {
  SourceOptions o;
  o.radar_topic = "/hugin_raf_1/radar_data";
  const std::string e = data_error(*dir_ / "dataset.bag", o);
  EXPECT_MENTIONS(e, "no topic /hugin_raf_1/radar_data");
  EXPECT_MENTIONS(e, "/radar/points (sensor_msgs/PointCloud2)");
}

TEST_F(DatasetErrors, TopicOfTheWrongTypeNamesBothTypes) {
  SourceOptions o;
  o.radar_topic = "/imu/data";
  EXPECT_MENTIONS(data_error(*dir_ / "dataset.bag", o), "topic /imu/data is sensor_msgs/Imu, expected sensor_msgs/PointCloud2");
}

TEST_F(DatasetErrors, MissingFieldNamesTheFieldTheProfileAndTheFieldsPresent) {
  SourceOptions o;
  o.profile = "reve";
  const std::string e = data_error(*dir_ / "dataset.bag", o);
  EXPECT_MENTIONS(e, "/radar/points: PointCloud2 has no field 'v_doppler_mps'");
  EXPECT_MENTIONS(e, "profile 'reve'");
  EXPECT_MENTIONS(e, "fields present: x, y, z, doppler");
}

TEST_F(DatasetErrors, MissingTransformNamesTheFrames) {
  SourceOptions o;
  o.radar_frame = "hugin_raf_1";
  const std::string e = data_error(*dir_ / "dataset.bag", o);
  EXPECT_MENTIONS(e, "no transform base_link → hugin_raf_1 (radar)");
  EXPECT_MENTIONS(e, "calibration file");
}

TEST_F(DatasetErrors, UnknownProfileIsAUsageErrorListingTheProfiles) {
  SourceOptions o;
  o.profile = "arbe";
  try {
    MeasurementSource::open(*dir_ / "dataset.bag", o);
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_MENTIONS(std::string(e.what()), "allowed: raydar, reve, hugin, 4dradarslam");
  }
  o.profile = "raydar";
  o.field_names = {{"velocity", "rdot"}};
  EXPECT_THROW(MeasurementSource::open(*dir_ / "dataset.bag", o), UsageError);
}

TEST_F(DatasetErrors, CalibrationFileOverridesTheBagsTransforms) {
  const auto d = copy("calfile");
  std::ofstream(d / "other.yaml") << "T_B_radar: {xyz: [5, 6, 7], qxyzw: [0, 0, 0, 1]}\nT_B_imu: {xyz: [1, 2, 3], qxyzw: [0, 0, 0, 1]}\n";
  SourceOptions o;
  o.radar_frame = "hugin_raf_1";  // absent from /tf_static: the file must be used instead
  o.calibration_file = d / "other.yaml";
  auto src = MeasurementSource::open(d / "dataset.bag", o);
  EXPECT_EQ(src->calibration().T_B_radar.translation(), Vec3(5, 6, 7));
  EXPECT_EQ(src->calibration().T_B_imu.translation(), Vec3(1, 2, 3));
  std::filesystem::remove_all(d);
}

TEST(DatasetWriterErrors, ExtraCalibrationYamlMayNotRedefineTheExtrinsics) {
  const auto d = testing::fresh_dir("errors_extra");
  EXPECT_THROW(DatasetWriter(d, DatasetOptions{}, Calibration{}, "T_B_radar: 1\n"), UsageError);
  EXPECT_THROW(DatasetWriter(d, DatasetOptions{}, Calibration{}, "presets: [unclosed\n"), UsageError);
  DatasetOptions bad;
  bad.profile = "nope";
  EXPECT_THROW(DatasetWriter(d, bad, Calibration{}), UsageError);
  bad.profile = "raydar";
  bad.compression = "zstd";
  EXPECT_THROW(DatasetWriter(d, bad, Calibration{}), UsageError);
  EXPECT_FALSE(std::filesystem::exists(d / "dataset.bag"));
  EXPECT_FALSE(std::filesystem::exists(d / "dataset.bag.partial"));
  std::filesystem::remove_all(d);
}

}  // namespace
}  // namespace raydar
