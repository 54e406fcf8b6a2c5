// A method a program on the installed package brings (RunRequest::user_methods, #17 item 2) runs
// inside the pipeline `raydar run` uses: the same stream, timing and scoring as a built-in; a bad
// id is a usage error before anything is written.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/files.hpp"
#include "app/run.hpp"
#include "odometry/imu_doppler.hpp"
#include "sim/config.hpp"
#include "tests/support/recording_streams.hpp"

namespace fs = std::filesystem;
using namespace raydar;

namespace {

// The built-in imu_doppler under another id: with the same seed it draws the same RANSAC streams.
UserMethod imu_doppler_as(const std::string& id) {
  return {id, [](std::uint64_t seed) { return std::make_unique<ImuDoppler>(ImuDopplerConfig{}, seed); }};
}

// imu_doppler that counts the scans it was handed with per-point truth.
class TruthProbe : public ImuDoppler {
 public:
  TruthProbe(std::uint64_t seed, std::size_t* with_truth, std::size_t* scans)
      : ImuDoppler({}, seed), with_truth_(with_truth), scans_(scans) {}
  std::optional<OdometryEstimate> add_radar(const RadarScan& scan) override {
    *with_truth_ += scan.truth.empty() ? 0 : 1;
    *scans_ += 1;
    return ImuDoppler::add_radar(scan);
  }

 private:
  std::size_t *with_truth_, *scans_;
};

}  // namespace

TEST(UserMethod, RunsBesideTheScenariosMethodsAndIsScoredTheSameWay) {
  const fs::path dir = raydar::testing::fresh_dir("user_method");
  RunRequest req;
  req.scenario_path = RAYDAR_SOURCE_DIR "/tests/data/tiny.yaml";
  // The plumbing, not the sensor, is under test: a 2 Hz radar of one sub-ray per beam keeps the run
  // short under the sanitizers (2.6 s against tiny's 7.5 s in Release; ~20× that under ASan).
  req.overrides = {"methods=[imu_doppler]", "radar.rate_hz=2", "radar.subrays_azimuth=1", "radar.subrays_elevation=1"};
  req.out = dir / "out";
  req.plots = false;
  req.user_methods = {imu_doppler_as("my_copy")};
  run_scenario(req);
  const nlohmann::json m = nlohmann::json::parse(read_file(req.out / "metrics.json"));
  ASSERT_TRUE(m["methods"].contains("my_copy"));
  const nlohmann::json &mine = m["methods"]["my_copy"], &builtin = m["methods"]["imu_doppler"];
  EXPECT_EQ(mine["final_drift_pct"], builtin["final_drift_pct"]);
  EXPECT_EQ(mine["ape_trans_m"], builtin["ape_trans_m"]);
  EXPECT_EQ(mine["rpe_10m"], builtin["rpe_10m"]);
  EXPECT_EQ(read_file(req.out / "estimates" / "my_copy.tum"), read_file(req.out / "estimates" / "imu_doppler.tum"));
  EXPECT_GT(mine["runtime_ms_per_scan"].get<double>(), 0.0);
  fs::remove_all(dir);
}

TEST(UserMethod, GetsTheScansWithoutTheirPerPointTruth) {
  const Config cfg = Config::from_string("{}", "empty.yaml");
  std::size_t with_truth = 0, scans = 0;
  OdometrySuite suite({"imu_doppler"}, cfg.root().section("odometry"), 1,
                      {UserMethod{"probe", [&](std::uint64_t seed) { return std::make_unique<TruthProbe>(seed, &with_truth, &scans); }}});
  std::vector<MeasurementEvent> events(2);
  events[0].kind = MeasurementEvent::Kind::imu;
  events[1].kind = MeasurementEvent::Kind::radar;
  events[1].scan.points.resize(3);
  events[1].scan.truth.resize(3);  // as the simulator hands them out (the dataset's PLY columns)
  suite.feed(events);
  EXPECT_EQ(scans, 1u);
  EXPECT_EQ(with_truth, 0u);
  EXPECT_EQ(events[1].scan.truth.size(), 3u) << "the built-ins' and the recorder's events keep it";
}

TEST(UserMethod, ABadRepeatedOrBuiltInIdIsAUsageError) {
  const Config cfg = Config::from_string("{}", "empty.yaml");
  const ConfigNode odometry = cfg.root().section("odometry");
  for (const auto& ids : std::vector<std::vector<std::string>>{{"imu_doppler"}, {""}, {"a/b"}, {"../x"}, {"mine", "mine"}}) {
    std::vector<UserMethod> user;
    for (const auto& id : ids) user.push_back(imu_doppler_as(id));
    EXPECT_THROW(OdometrySuite({"imu_doppler"}, odometry, 1, user), UsageError) << ids.front();
  }
  EXPECT_THROW(OdometrySuite({}, odometry, 1, {UserMethod{"no_factory", {}}}), UsageError);
  EXPECT_NO_THROW(OdometrySuite({}, odometry, 1, {imu_doppler_as("my-rio_2")}));
}

TEST(UserMethod, ABadIdFailsBeforeTheOutputIsWritten) {
  const fs::path dir = raydar::testing::fresh_dir("user_method_bad");
  RunRequest req;
  req.scenario_path = RAYDAR_SOURCE_DIR "/tests/data/tiny.yaml";
  req.out = dir / "out";
  req.plots = false;
  req.user_methods = {imu_doppler_as("ekf")};
  EXPECT_THROW(run_scenario(req), UsageError);
  EXPECT_FALSE(fs::exists(req.out));
  fs::remove_all(dir);
}
