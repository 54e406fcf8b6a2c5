// The one stream: the simulator is a measurement source like a recording, so the suite gets the
// same events from a simulation as from its dataset folder or bag replayed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <filesystem>
#include <vector>

#include "app/simulated_source.hpp"
#include "app/suite.hpp"
#include "recording/dataset_reader.hpp"
#include "recording/dataset_time.hpp"
#include "recording/dataset_writer.hpp"
#include "sensors/imu_config.hpp"
#include "sim/config.hpp"
#include "tests/support/imu_drives.hpp"
#include "tests/support/radar_worlds.hpp"
#include "tests/support/recording_streams.hpp"

using namespace raydar;

namespace {

// What the suite is fed, event by event: the kind and the times, and for a scan its seq and points.
struct Fed {
  bool imu;
  std::int64_t t_meas_ns, stamp_ns, arrival_ns;
  std::uint32_t seq;
  std::size_t points;
};

struct Rig {
  World world = radar_test::box_room(40.0, 20.0, 8.0);
  Trajectory truth = radar_test::constant_motion(Vec3(5.0, 10.0, 1.0), Vec3(3.0, 0.0, 0.0), 0.0, 0.1, 2.5);
  Calibration mounts{radar_test::mount(Vec3(1.0, 0.0, 1.2), 0.05), radar_test::mount(Vec3(0.3, 0.0, 1.0))};
  RadarConfig radar = radar_preset("hugin_a3");
  ImuConfig imu = test::preset_config("xsens_mti30");
  Config odometry_cfg = Config::from_string("{}", "test.yaml");

  SimulatedSource source(double window_s) const { return SimulatedSource(truth, world, mounts, radar, imu, 3, window_s); }
};

// Streams `source` into a one-method suite, recording what it is fed (and handing each event to
// `also`).
std::vector<Fed> feed(MeasurementSource& source, const Rig& rig,
                      const std::function<void(const MeasurementEvent&)>& also = {}) {
  OdometrySuite suite({"imu_doppler"}, rig.odometry_cfg.root().section("odometry"), 3);
  suite.set_calibration(source.calibration());
  std::vector<Fed> fed;
  const std::size_t scans = stream_to_suite(source, suite, [&](const MeasurementEvent& e) {
    const bool imu = e.kind == MeasurementEvent::Kind::imu;
    const double t_meas = imu ? e.imu.t_meas : e.scan.t_meas, stamp = imu ? e.imu.stamp : e.scan.stamp;
    fed.push_back({imu, to_ns(t_meas), to_ns(stamp), to_ns(e.arrival()), imu ? 0u : e.scan.seq, imu ? 0 : e.scan.points.size()});
    if (also) also(e);
  });
  EXPECT_EQ(scans, static_cast<std::size_t>(std::count_if(fed.begin(), fed.end(), [](const Fed& f) { return !f.imu; })));
  EXPECT_FALSE(suite.estimates(0).empty());
  return fed;
}

void expect_same_stream(const std::vector<Fed>& got, const std::vector<Fed>& want, bool has_t_meas, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE(std::string(what) + ": event " + std::to_string(i));
    ASSERT_EQ(got[i].imu, want[i].imu);
    if (has_t_meas) {
      EXPECT_EQ(got[i].t_meas_ns, want[i].t_meas_ns);
    }
    EXPECT_EQ(got[i].stamp_ns, want[i].stamp_ns);
    EXPECT_EQ(got[i].arrival_ns, want[i].arrival_ns);
    EXPECT_EQ(got[i].seq, want[i].seq);
    EXPECT_EQ(got[i].points, want[i].points);
  }
}

}  // namespace

TEST(AppStream, SimulatedSourceYieldsEveryScanAndSampleInArrivalOrderImuFirstOnTies) {
  const Rig rig;
  SimulatedSource source = rig.source(0.5);
  const std::vector<Fed> fed = feed(source, rig);
  std::uint32_t next_seq = 0;
  std::size_t imu = 0, points = 0;
  for (std::size_t i = 0; i < fed.size(); ++i) {
    if (fed[i].imu) {
      ++imu;
    } else {
      EXPECT_EQ(fed[i].seq, next_seq++);
      points += fed[i].points;
    }
    if (i == 0) continue;
    ASSERT_LE(fed[i - 1].arrival_ns, fed[i].arrival_ns) << "event " << i;
    if (fed[i - 1].arrival_ns == fed[i].arrival_ns) {
      EXPECT_FALSE(!fed[i - 1].imu && fed[i].imu) << "event " << i;
    }
  }
  EXPECT_EQ(next_seq, source.scan_count());
  EXPECT_GT(next_seq, 30u);            // 16 Hz over 2.5 s
  EXPECT_GT(imu, 900u);                // 400 Hz
  EXPECT_GT(points, 100u * next_seq);  // the room's walls are seen
}

TEST(AppStream, WindowLengthChangesNoEvent) {
  const Rig rig;
  SimulatedSource a = rig.source(0.1), b = rig.source(60.0);
  std::vector<RadarScan> scans_a, scans_b;
  auto keep = [](std::vector<RadarScan>& scans) {
    return [&scans](const MeasurementEvent& e) {
      if (e.kind == MeasurementEvent::Kind::radar) scans.push_back(e.scan);
    };
  };
  const auto fed_a = feed(a, rig, keep(scans_a));
  const auto fed_b = feed(b, rig, keep(scans_b));
  expect_same_stream(fed_a, fed_b, true, "window 0.1 s vs 60 s");
  ASSERT_EQ(scans_a.size(), scans_b.size());
  for (std::size_t k = 0; k < scans_a.size(); ++k) {
    ASSERT_EQ(scans_a[k].points.size(), scans_b[k].points.size());
    for (std::size_t i = 0; i < scans_a[k].points.size(); ++i)
      ASSERT_TRUE(raydar::testing::same_bits(scans_a[k].points[i], scans_b[k].points[i])) << "scan " << k << " point " << i;
  }
}

// The array-calibration residual is a property of one sensor instance, drawn from the run's seed:
// with every other random effect off (ideal preset), two seeds give two biases, so the same scans
// differ; with the residual off the seed changes nothing.
TEST(AppStream, TheRadarsCalibrationResidualComesFromTheRunsSeed) {
  Rig rig;
  rig.radar = radar_preset("ideal");
  auto first_scan = [&](std::uint64_t seed) {
    SimulatedSource source(rig.truth, rig.world, rig.mounts, rig.radar, rig.imu, seed, 0.5);
    MeasurementEvent e;
    while (source.next(e))
      if (e.kind == MeasurementEvent::Kind::radar) return e.scan;
    ADD_FAILURE() << "no scan";
    return RadarScan{};
  };
  auto same = [](const RadarScan& a, const RadarScan& b) {
    if (a.points.size() != b.points.size()) return false;
    for (std::size_t i = 0; i < a.points.size(); ++i)
      if (!raydar::testing::same_bits(a.points[i], b.points[i])) return false;
    return true;
  };
  EXPECT_TRUE(same(first_scan(3), first_scan(4)));
  rig.radar.calibration_residual_rms_deg = 0.5;
  const RadarScan a = first_scan(3);
  EXPECT_GT(a.points.size(), 100u);
  EXPECT_TRUE(same(a, first_scan(3)));
  EXPECT_FALSE(same(a, first_scan(4)));
}

TEST(AppStream, SimulatedStreamWrittenAndReplayedFeedsTheSuiteTheSameEvents) {
  const Rig rig;
  const auto dir = raydar::testing::fresh_dir("app_stream");
  std::vector<Fed> simulated;
  {
    DatasetWriter writer(dir, DatasetOptions{}, rig.mounts);
    SimulatedSource source = rig.source(0.5);
    simulated = feed(source, rig, [&](const MeasurementEvent& e) {
      if (e.kind == MeasurementEvent::Kind::imu) {
        writer.add_imu(e.imu);
      } else {
        writer.add_scan(e.scan);
      }
    });
    writer.finish();
  }
  auto folder = MeasurementSource::open(dir);
  expect_same_stream(feed(*folder, rig), simulated, true, "dataset folder");
  auto bag = MeasurementSource::open(dir / "dataset.bag");
  // A bag has no t_meas (it reads back as the stamp).
  expect_same_stream(feed(*bag, rig), simulated, false, "ROS1 bag");
  std::filesystem::remove_all(dir);
}
