#pragma once
// A small synthetic measurement stream with known values, shared by the dataset and bag tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "recording/dataset_reader.hpp"
#include "recording/dataset_time.hpp"
#include "recording/dataset_writer.hpp"
#include "sim/rng.hpp"

namespace raydar::testing {

struct Synthetic {
  Calibration calibration;
  std::vector<ImuSample> imu;       // in t_meas order
  std::vector<RadarScan> scans;     // in t_meas order
  std::vector<TrajectoryState> truth;
};

// 400 Hz IMU with 2.5 ms latency (no AHRS orientation on the first 5 samples), 16 Hz radar with
// 0.1 s latency and 0…40 points per scan (scan 2 empty), 100 Hz truth, over `duration_s`.
// Points are geometrically consistent (range = |p|, azimuth, elevation from p) so that profiles
// without those fields derive the same values.
inline Synthetic make_synthetic(double duration_s = 1.0, bool with_truth_channel = true) {
  Synthetic s;
  s.calibration.T_B_radar = make_iso(Quat(Eigen::AngleAxisd(0.13, Vec3(0.2, 1.0, 0.1).normalized())), Vec3(1.2, -0.05, 1.7));
  s.calibration.T_B_imu = make_iso(Quat(Eigen::AngleAxisd(-M_PI / 2, Vec3::UnitZ())), Vec3(0.3, 0.0, 1.1));
  Rng rng = Rng::stream(7, "dataset_test");
  for (int i = 0; i * 0.0025 <= duration_s; ++i) {
    ImuSample m;
    m.t_meas = 0.0025 * i;
    m.stamp = m.t_meas + 0.0001;
    m.arrival = m.t_meas + 0.0025;
    m.gyro_rps = Vec3(rng.normal(), rng.normal(), rng.normal()) * 0.1;
    m.accel_mps2 = Vec3(rng.normal(), rng.normal(), 9.80665 + rng.normal());
    m.has_orientation = i >= 5;
    if (m.has_orientation) m.q_N_S = Quat(Eigen::AngleAxisd(0.01 * i, Vec3(0.1, 0.2, 1.0).normalized()));
    s.imu.push_back(m);
  }
  for (int k = 0; k * 0.0625 <= duration_s; ++k) {
    RadarScan scan;
    scan.seq = 100 + static_cast<std::uint32_t>(k);
    scan.t_meas = 0.0625 * k + 0.01;
    scan.stamp = scan.t_meas - 0.015;
    scan.arrival = scan.t_meas + 0.1 + 0.001 * k;
    const int n = k == 2 ? 0 : 10 + (7 * k) % 31;
    for (int j = 0; j < n; ++j) {
      RadarPoint p;
      p.x = static_cast<float>(rng.uniform(1.0, 40.0));
      p.y = static_cast<float>(rng.uniform(-20.0, 20.0));
      p.z = static_cast<float>(rng.uniform(-5.0, 5.0));
      p.doppler = static_cast<float>(rng.normal() * 3.0);
      p.snr_db = static_cast<float>(rng.uniform(5.0, 40.0));
      p.power = static_cast<float>(p.snr_db + rng.uniform(-90.0, -60.0));
      const double x = p.x, y = p.y, z = p.z;
      p.range = static_cast<float>(std::sqrt(x * x + y * y + z * z));
      p.azimuth = static_cast<float>(std::atan2(y, x));
      p.elevation = static_cast<float>(std::atan2(z, std::hypot(x, y)));
      scan.points.push_back(p);
      if (with_truth_channel) {
        RadarPointTruth t;
        t.range = p.range + 0.01f;
        t.doppler = p.doppler - 0.02f;
        t.vx = static_cast<float>(j);
        t.vy = -1.5f;
        t.vz = 0.25f;
        t.material = static_cast<std::uint16_t>(j % 5);
        t.object_id = j % 3 == 0 ? 70000u + j : 0u;
        t.flags = static_cast<std::uint8_t>(j % 16);
        scan.truth.push_back(t);
      }
    }
    s.scans.push_back(scan);
  }
  for (int i = 0; i * 0.01 <= duration_s; ++i) {
    TrajectoryState x;
    x.t = 0.01 * i;
    x.p_W = Vec3(2.0 * x.t, 0.1 * x.t * x.t, 0.01 * std::sin(x.t));
    x.q_W_B = Quat(Eigen::AngleAxisd(0.2 * x.t, Vec3::UnitZ()));
    x.v_W = Vec3(2.0, 0.2 * x.t, 0.01 * std::cos(x.t));
    x.a_W = Vec3(0.0, 0.2, -0.01 * std::sin(x.t));
    x.omega_B = Vec3(0.0, 0.0, 0.2);
    x.alpha_B = Vec3(0.0, 0.0, 0.0);
    s.truth.push_back(x);
  }
  return s;
}

// Hands the stream to the writer in measurement order, as a simulation produces it: at each IMU
// tick, the scans and truth states measured up to then.
inline void write_synthetic(DatasetWriter& w, const Synthetic& s) {
  std::size_t k = 0, j = 0;
  for (const ImuSample& m : s.imu) {
    while (k < s.scans.size() && s.scans[k].t_meas <= m.t_meas) w.add_scan(s.scans[k++]);
    while (j < s.truth.size() && s.truth[j].t <= m.t_meas) w.add_truth(s.truth[j++]);
    w.add_imu(m);
  }
  while (k < s.scans.size()) w.add_scan(s.scans[k++]);
  while (j < s.truth.size()) w.add_truth(s.truth[j++]);
}

// The events a reader must yield: all IMU samples and scans by arrival, IMU first on ties.
struct Expected {
  bool imu;
  std::size_t index;
  double arrival;
};
inline std::vector<Expected> expected_order(const Synthetic& s) {
  std::vector<Expected> e;
  for (std::size_t i = 0; i < s.imu.size(); ++i) e.push_back({true, i, s.imu[i].arrival});
  for (std::size_t i = 0; i < s.scans.size(); ++i) e.push_back({false, i, s.scans[i].arrival});
  std::stable_sort(e.begin(), e.end(), [](const Expected& a, const Expected& b) {
    const auto ta = to_ns(a.arrival), tb = to_ns(b.arrival);
    return ta != tb ? ta < tb : (a.imu && !b.imu);
  });
  return e;
}

inline void expect_same_time(double got, double want, const char* what) {
  EXPECT_EQ(to_ns(got), to_ns(want)) << what << ": " << got << " vs " << want;
}

inline bool same_bits(const RadarPoint& a, const RadarPoint& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("raydar_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

// Runs a command and returns its standard output; fails the test on a non-zero exit.
inline std::string run_command(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) {
    ADD_FAILURE() << "cannot run: " << cmd;
    return out;
  }
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int rc = ::pclose(p);
  EXPECT_EQ(rc, 0) << "command failed: " << cmd << "\noutput:\n" << out;
  return out;
}

// Debian's python3 (python3-rosbag lives in its dist-packages, not in a user's virtualenv).
inline std::string system_python() { return std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

}  // namespace raydar::testing
