// Dataset folder and bag: what is written reads back exactly, in arrival order, and ROS's own
// tools (python3-rosbag) and numpy read the files.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/support/recording_streams.hpp"
#include "recording/ply_cloud.hpp"
#include "sim/error.hpp"
#include "sim/tum.hpp"

namespace raydar {
namespace {

using testing::Synthetic;

class DatasetRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synthetic_ = new Synthetic(testing::make_synthetic());
    dir_ = new std::filesystem::path(testing::fresh_dir("roundtrip"));
    DatasetWriter w(*dir_, DatasetOptions{}, synthetic_->calibration, "presets:\n  radar: hugin_a3\n  imu: xsens_mti30\n");
    testing::write_synthetic(w, *synthetic_);
    w.finish();
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete synthetic_;
  }

  // Reads every event and checks it against the synthetic stream in arrival order.
  static void expect_stream(MeasurementSource& src, bool from_bag) {
    const Synthetic& s = *synthetic_;
    const auto order = testing::expected_order(s);
    MeasurementEvent ev;
    std::size_t n = 0;
    while (src.next(ev)) {
      ASSERT_LT(n, order.size());
      const auto& want = order[n++];
      ASSERT_EQ(ev.kind == MeasurementEvent::Kind::imu, want.imu) << "event " << n;
      if (want.imu) {
        const ImuSample& a = ev.imu;
        const ImuSample& b = s.imu[want.index];
        testing::expect_same_time(a.stamp, b.stamp, "imu stamp");
        testing::expect_same_time(a.arrival, b.arrival, "imu arrival");
        testing::expect_same_time(a.t_meas, from_bag ? b.stamp : b.t_meas, "imu t_meas");
        for (int i = 0; i < 3; ++i) {
          EXPECT_EQ(a.gyro_rps[i], b.gyro_rps[i]);  // doubles, bit-identical
          EXPECT_EQ(a.accel_mps2[i], b.accel_mps2[i]);
        }
        EXPECT_EQ(a.has_orientation, b.has_orientation);
        EXPECT_EQ(a.q_N_S.coeffs(), b.q_N_S.coeffs());
      } else {
        const RadarScan& a = ev.scan;
        const RadarScan& b = s.scans[want.index];
        EXPECT_EQ(a.seq, b.seq);
        testing::expect_same_time(a.stamp, b.stamp, "scan stamp");
        testing::expect_same_time(a.arrival, b.arrival, "scan arrival");
        testing::expect_same_time(a.t_meas, from_bag ? b.stamp : b.t_meas, "scan t_meas");
        ASSERT_EQ(a.points.size(), b.points.size()) << "scan " << b.seq;
        for (std::size_t i = 0; i < a.points.size(); ++i)
          EXPECT_TRUE(testing::same_bits(a.points[i], b.points[i])) << "scan " << b.seq << " point " << i;
        if (from_bag) {
          EXPECT_TRUE(a.truth.empty());
        } else {
          ASSERT_EQ(a.truth.size(), b.truth.size());
          for (std::size_t i = 0; i < a.truth.size(); ++i) {
            EXPECT_EQ(std::memcmp(&a.truth[i].range, &b.truth[i].range, 5 * sizeof(float)), 0);
            EXPECT_EQ(a.truth[i].material, b.truth[i].material);
            EXPECT_EQ(a.truth[i].object_id, b.truth[i].object_id);
            EXPECT_EQ(a.truth[i].flags, b.truth[i].flags);
          }
        }
      }
    }
    EXPECT_EQ(n, order.size());
  }

  static void expect_calibration(const Calibration& c) {
    EXPECT_LT((c.T_B_radar.matrix() - synthetic_->calibration.T_B_radar.matrix()).norm(), 1e-14);
    EXPECT_LT((c.T_B_imu.matrix() - synthetic_->calibration.T_B_imu.matrix()).norm(), 1e-14);
  }

  static Synthetic* synthetic_;
  static std::filesystem::path* dir_;
};
Synthetic* DatasetRoundTrip::synthetic_ = nullptr;
std::filesystem::path* DatasetRoundTrip::dir_ = nullptr;

TEST_F(DatasetRoundTrip, WritesTheDocumentedLayout) {
  for (const char* f : {"truth.tum", "truth_full.csv", "imu.csv", "radar/scans.csv", "calibration.yaml", "dataset.bag"})
    EXPECT_TRUE(std::filesystem::exists(*dir_ / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(*dir_ / "dataset.bag.partial"));
  for (const auto& scan : synthetic_->scans) {
    char name[32];
    std::snprintf(name, sizeof name, "radar/%06u.ply", scan.seq);
    EXPECT_TRUE(std::filesystem::exists(*dir_ / name)) << name;
  }
  std::ifstream cal(*dir_ / "calibration.yaml");
  std::stringstream text;
  text << cal.rdbuf();
  EXPECT_NE(text.str().find("radar: hugin_a3"), std::string::npos) << "the caller's extra YAML is kept";
}

TEST_F(DatasetRoundTrip, FolderReadsBackEveryFieldExactlyInArrivalOrder) {
  auto src = MeasurementSource::open(*dir_);
  EXPECT_NE(src->describe().find("folder"), std::string::npos);
  expect_calibration(src->calibration());
  expect_stream(*src, false);
}

TEST_F(DatasetRoundTrip, BagReadsBackEveryFieldExactlyInArrivalOrder) {
  auto src = MeasurementSource::open(*dir_ / "dataset.bag");
  EXPECT_NE(src->describe().find("bag"), std::string::npos);
  expect_calibration(src->calibration());
  expect_stream(*src, true);
}

TEST_F(DatasetRoundTrip, FolderAndBagGiveBitIdenticalTimes) {
  auto a = MeasurementSource::open(*dir_);
  auto b = MeasurementSource::open(*dir_ / "dataset.bag");
  MeasurementEvent ea, eb;
  std::size_t n = 0;
  while (a->next(ea)) {
    ASSERT_TRUE(b->next(eb));
    ASSERT_EQ(ea.kind, eb.kind);
    EXPECT_EQ(ea.arrival(), eb.arrival()) << "event " << n;
    if (ea.kind == MeasurementEvent::Kind::radar) EXPECT_EQ(ea.scan.stamp, eb.scan.stamp);
    else EXPECT_EQ(ea.imu.stamp, eb.imu.stamp);
    ++n;
  }
  EXPECT_FALSE(b->next(eb));
  EXPECT_EQ(n, synthetic_->imu.size() + synthetic_->scans.size());
}

TEST_F(DatasetRoundTrip, TruthReadsBackFromTumCsvAndBag) {
  const auto& truth = synthetic_->truth;
  const PoseTrajectory tum = read_tum((*dir_ / "truth.tum").string());
  ASSERT_EQ(tum.size(), truth.size());
  const PoseTrajectory from_folder = MeasurementSource::open(*dir_)->ground_truth();
  const PoseTrajectory from_bag = MeasurementSource::open(*dir_ / "dataset.bag")->ground_truth();
  ASSERT_EQ(from_folder.size(), truth.size());
  ASSERT_EQ(from_bag.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_NEAR(tum[i].t, truth[i].t, 1e-9);
    EXPECT_LT((tum[i].p_W - truth[i].p_W).norm(), 2e-9);  // TUM keeps 9 decimals
    testing::expect_same_time(from_bag[i].t, truth[i].t, "odom stamp");
    EXPECT_EQ(from_bag[i].p_W, truth[i].p_W);  // float64 in the bag: exact
    EXPECT_LT(from_bag[i].q_W_B.angularDistance(truth[i].q_W_B), 1e-15);
  }
  // truth_full.csv: %.17g columns read back bit-identical.
  std::ifstream csv(*dir_ / "truth_full.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.substr(0, 22), "t,p_W_x,p_W_y,p_W_z,q_");
  for (std::size_t i = 0; i < truth.size(); ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) v.push_back(std::strtod(f.c_str(), nullptr));
    ASSERT_EQ(v.size(), 20u);
    EXPECT_EQ(v[1], truth[i].p_W.x());
    EXPECT_EQ(v[8], truth[i].v_W.x());
    EXPECT_EQ(v[13], truth[i].omega_B.z());
    EXPECT_EQ(v[15], truth[i].a_W.y());
  }
}

// Walks the bag's records in file order (ROS bag format 2.0: header length, "name=value" fields,
// data length, data; chunks hold message records) and returns each message's record time.
std::vector<std::int64_t> record_times_in_file_order(const std::filesystem::path& bag) {
  std::ifstream in(bag, std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  std::vector<std::int64_t> times;
  auto u32 = [](const char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
  };
  // Parses records in [pos, end); recurses into uncompressed chunks.
  std::function<void(std::size_t, std::size_t)> walk = [&](std::size_t pos, std::size_t end) {
    while (pos + 8 <= end) {
      const std::uint32_t hlen = u32(&all[pos]);
      const std::size_t hbeg = pos + 4, hend = hbeg + hlen;
      char op = 0;
      std::string compression;
      std::int64_t t = 0;
      for (std::size_t f = hbeg; f < hend;) {
        const std::uint32_t flen = u32(&all[f]);
        const std::string field = all.substr(f + 4, flen);
        const auto eq = field.find('=');
        const std::string key = field.substr(0, eq), val = field.substr(eq + 1);
        if (key == "op") op = val[0];
        if (key == "compression") compression = val;
        if (key == "time") t = static_cast<std::int64_t>(u32(val.data())) * 1'000'000'000 + u32(val.data() + 4);
        f += 4 + flen;
      }
      const std::uint32_t dlen = u32(&all[hend]);
      if (op == 0x02) times.push_back(t);
      if (op == 0x05) {
        EXPECT_EQ(compression, "none");
        walk(hend + 4, hend + 4 + dlen);
      }
      pos = hend + 4 + dlen;
    }
  };
  walk(13, all.size());
  return times;
}

TEST_F(DatasetRoundTrip, BagMessagesAreWrittenInRecordTimeOrder) {
  const auto times = record_times_in_file_order(*dir_ / "dataset.bag");
  const std::size_t expected = synthetic_->imu.size() + synthetic_->scans.size() + synthetic_->truth.size() + 1;
  ASSERT_EQ(times.size(), expected);  // + one /tf_static
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  // The writer was handed the scans 0.1 s before their arrival: the order really was changed.
  EXPECT_EQ(times.front(), kRosEpochOffsetSec * 1'000'000'000);
}

TEST_F(DatasetRoundTrip, RosbagPythonReadsTopicsTypesFieldsAndStamps) {
  const std::string script = R"PY(
import rosbag, struct, sys
bag = rosbag.Bag(sys.argv[1])
info = bag.get_type_and_topic_info().topics
for t in sorted(info): print('topic', t, info[t].msg_type, info[t].message_count)
first = True
for topic, msg, t in bag.read_messages(topics=['/radar/points']):
    if first and msg.width > 0:
        print('fields', ' '.join(f.name for f in msg.fields), msg.point_step, msg.header.frame_id)
        print('point0', ' '.join(repr(v) for v in struct.unpack_from('<9f', msg.data, 0)))
        first = False
    print('scan', msg.header.seq, msg.header.stamp.to_nsec(), t.to_nsec(), msg.width)
for topic, msg, t in bag.read_messages(topics=['/tf_static']):
    for tr in msg.transforms: print('tf', tr.header.frame_id, tr.child_frame_id, repr(tr.transform.translation.x))
n = 0
for topic, msg, t in bag.read_messages(topics=['/imu/data']):
    if n == 0: print('imu0', msg.header.frame_id, msg.orientation_covariance[0], repr(msg.angular_velocity.x))
    if n == 5: print('imu5', msg.orientation_covariance[0], repr(msg.orientation.w))
    n += 1
for topic, msg, t in bag.read_messages(topics=['/ground_truth/odom']):
    print('odom', msg.header.frame_id, msg.child_frame_id, repr(msg.twist.twist.angular.z))
    break
)PY";
  const auto script_path = *dir_ / "check.py";
  std::ofstream(script_path) << script;
  const std::string out =
      testing::run_command(testing::system_python() + " " + script_path.string() + " " + (*dir_ / "dataset.bag").string());
  const Synthetic& s = *synthetic_;
  auto has = [&](const std::string& line) { return out.find(line + "\n") != std::string::npos; };
  EXPECT_TRUE(has("topic /ground_truth/odom nav_msgs/Odometry " + std::to_string(s.truth.size()))) << out;
  EXPECT_TRUE(has("topic /imu/data sensor_msgs/Imu " + std::to_string(s.imu.size()))) << out;
  EXPECT_TRUE(has("topic /radar/points sensor_msgs/PointCloud2 " + std::to_string(s.scans.size()))) << out;
  EXPECT_TRUE(has("topic /tf_static tf2_msgs/TFMessage 1")) << out;
  EXPECT_TRUE(has("fields x y z doppler snr_db power range azimuth elevation 36 radar")) << out;
  const RadarPoint& p0 = s.scans[0].points[0];
  char buf[512];
  std::snprintf(buf, sizeof buf, "point0 %.9g %.9g %.9g", p0.x, p0.y, p0.z);
  std::istringstream lines(out);
  bool saw_point = false;
  for (std::string l; std::getline(lines, l);)
    if (l.rfind("point0 ", 0) == 0) {
      saw_point = true;
      std::istringstream v(l.substr(7));
      float f[9];
      for (float& x : f) v >> x;
      EXPECT_EQ(std::memcmp(f, &p0, sizeof f), 0) << l << " vs " << buf;
    }
  EXPECT_TRUE(saw_point) << out;
  for (const RadarScan& scan : s.scans) {
    const std::int64_t base = kRosEpochOffsetSec * 1'000'000'000;
    EXPECT_TRUE(has("scan " + std::to_string(scan.seq) + " " + std::to_string(base + to_ns(scan.stamp)) + " " +
                    std::to_string(base + to_ns(scan.arrival)) + " " + std::to_string(scan.points.size())))
        << "scan " << scan.seq << "\n" << out;
  }
  EXPECT_TRUE(has("tf base_link radar 1.2")) << out;
  EXPECT_TRUE(has("tf base_link imu 0.3")) << out;
  EXPECT_TRUE(out.find("imu0 imu -1.0 ") != std::string::npos) << out;
  const auto imu5 = out.find("imu5 ");
  ASSERT_NE(imu5, std::string::npos) << out;
  double cov0 = 1, w5 = 0;
  std::istringstream(out.substr(imu5 + 5)) >> cov0 >> w5;
  EXPECT_EQ(cov0, 0.0);
  EXPECT_EQ(w5, s.imu[5].q_N_S.w());  // python's repr round-trips the double
  EXPECT_TRUE(has("odom world base_link 0.2")) << out;
}

TEST_F(DatasetRoundTrip, NumpyReadsThePlyScans) {
  const RadarScan& scan = synthetic_->scans[1];
  char name[32];
  std::snprintf(name, sizeof name, "%06u.ply", scan.seq);
  const std::string script = R"PY(
import numpy as np, sys
raw = open(sys.argv[1], 'rb').read()
end = raw.index(b'end_header\n') + len(b'end_header\n')
types = {'float': '<f4', 'uchar': 'u1', 'ushort': '<u2', 'uint': '<u4'}
props = [l.split() for l in raw[:end].decode().splitlines() if l.startswith('property')]
dt = np.dtype([(p[2], types[p[1]]) for p in props])
v = np.frombuffer(raw[end:], dtype=dt)
print(len(v), ' '.join(dt.names))
print(repr(float(v['doppler'][3])), int(v['object_id'][3]), int(v['flags'][5]))
)PY";
  const auto script_path = *dir_ / "ply.py";
  std::ofstream(script_path) << script;
  const std::string out =
      testing::run_command(testing::system_python() + " " + script_path.string() + " " + (*dir_ / "radar" / name).string());
  std::istringstream in(out);
  std::size_t n = 0;
  std::string names;
  in >> n;
  std::getline(in, names);
  EXPECT_EQ(n, scan.points.size());
  EXPECT_EQ(names, " x y z doppler snr_db power range azimuth elevation truth_range truth_doppler truth_vx truth_vy "
                   "truth_vz material object_id flags");
  double doppler = 0;
  unsigned object_id = 0, flags = 0;
  in >> doppler >> object_id >> flags;
  EXPECT_EQ(static_cast<float>(doppler), scan.points[3].doppler);
  EXPECT_EQ(object_id, scan.truth[3].object_id);
  EXPECT_EQ(flags, scan.truth[5].flags);
}

TEST(DatasetWriter, WritesMessagesHandedOverOutOfOrderWithinTheWindowInArrivalOrder) {
  const auto dir = testing::fresh_dir("window");
  Calibration cal;
  {
    DatasetWriter w(dir, DatasetOptions{}, cal);
    RadarScan late;
    late.seq = 1;
    late.t_meas = 1.0;
    late.stamp = 1.0;
    late.arrival = 1.3;  // 0.3 s latency: handed over before the IMU samples that arrive earlier
    w.add_scan(late);
    for (int i = 0; i < 100; ++i) {
      ImuSample m;
      m.t_meas = m.stamp = 1.0 + 0.01 * i;
      m.arrival = m.t_meas + 0.001;
      w.add_imu(m);
    }
    w.finish();
  }
  const auto times = record_times_in_file_order(dir / "dataset.bag");
  EXPECT_EQ(times.size(), 102u);
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  auto src = MeasurementSource::open(dir);
  MeasurementEvent ev;
  int k = 0, radar_at = -1;
  while (src->next(ev)) {
    if (ev.kind == MeasurementEvent::Kind::radar) radar_at = k;
    ++k;
  }
  EXPECT_EQ(radar_at, 30);  // after the 30 IMU samples arriving at 1.001 … 1.291
  std::filesystem::remove_all(dir);
}

TEST(DatasetWriter, MessageOlderThanTheWindowIsAnErrorNamingTheWindow) {
  const auto dir = testing::fresh_dir("late");
  DatasetOptions opt;
  opt.reorder_window_s = 0.5;
  DatasetWriter w(dir, opt, Calibration{});
  ImuSample m;
  for (int i = 0; i <= 200; ++i) {
    m.t_meas = m.stamp = m.arrival = 0.01 * i;
    w.add_imu(m);
  }
  RadarScan scan;
  scan.arrival = 1.0;  // 1 s behind the newest message: written messages are already past it
  try {
    w.add_scan(scan);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("reorder_window_s"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(DatasetWriter, WriterDestroyedBeforeFinishLeavesNoBag) {
  const auto dir = testing::fresh_dir("abort");
  const Synthetic s = testing::make_synthetic(0.3);
  try {
    DatasetWriter w(dir, DatasetOptions{}, s.calibration);
    testing::write_synthetic(w, s);
    throw std::runtime_error("simulated failure mid-run");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "dataset.bag"));
  EXPECT_FALSE(std::filesystem::exists(dir / "dataset.bag.partial"));
  std::filesystem::remove_all(dir);
}

TEST(DatasetWriter, BagOnlyFolderOpensThroughItsBag) {
  const auto dir = testing::fresh_dir("bagonly");
  const Synthetic s = testing::make_synthetic(0.3);
  DatasetOptions opt;
  opt.files = false;
  {
    DatasetWriter w(dir, opt, s.calibration);
    testing::write_synthetic(w, s);
    w.finish();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "imu.csv"));
  auto src = MeasurementSource::open(dir);
  EXPECT_NE(src->describe().find("bag"), std::string::npos);
  MeasurementEvent ev;
  std::size_t n = 0;
  while (src->next(ev)) ++n;
  EXPECT_EQ(n, s.imu.size() + s.scans.size());
  std::filesystem::remove_all(dir);
}

TEST(DatasetWriter, CompressedBagsReadBackTheSame) {
  const Synthetic s = testing::make_synthetic(0.3);
  for (const char* compression : {"lz4", "bz2"}) {
    const auto dir = testing::fresh_dir(std::string("compressed_") + compression);
    DatasetOptions opt;
    opt.files = false;
    opt.compression = compression;
    {
      DatasetWriter w(dir, opt, s.calibration);
      testing::write_synthetic(w, s);
      w.finish();
    }
    auto src = MeasurementSource::open(dir / "dataset.bag");
    MeasurementEvent ev;
    std::size_t points = 0, want = 0;
    while (src->next(ev))
      if (ev.kind == MeasurementEvent::Kind::radar) points += ev.scan.points.size();
    for (const auto& scan : s.scans) want += scan.points.size();
    EXPECT_EQ(points, want) << compression;
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace raydar
