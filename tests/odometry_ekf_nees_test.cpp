#include "odometry/nees.hpp"

#include <gtest/gtest.h>

#include "odometry/ekf.hpp"
#include "tests/support/odometry_synthetic.hpp"

namespace raydar {
namespace {

TEST(Nees, KnownErrorGivesItsMahalanobisDistance) {
  OdometryEstimate e;
  e.has_covariance = true;
  e.P = Eigen::Matrix<double, 9, 9>::Identity() * 0.04;  // σ = 0.2 on every axis
  e.p_W = Vec3(1, 2, 3);
  e.v_W = Vec3(4, 0, 0);
  e.q_W_B = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const Quat q_true = so3::exp(Vec3(0.0, 0.1, 0.0)) * e.q_W_B;  // R_true = Exp(δθ) R̂
  const double n = nees(e, Vec3(1.2, 2, 3), Vec3(4, -0.4, 0), q_true);
  EXPECT_NEAR(n, (0.04 + 0.16 + 0.01) / 0.04, 1e-9);
  EXPECT_NEAR(nees(e, e.p_W, e.v_W, e.q_W_B), 0.0, 1e-12);
}

TEST(Nees, EstimateWithoutCovarianceGivesNaN) {
  OdometryEstimate e;
  EXPECT_TRUE(std::isnan(nees(e, Vec3::Zero(), Vec3::Zero(), Quat::Identity())));
  e.has_covariance = true;  // P = 0: not positive definite
  EXPECT_TRUE(std::isnan(nees(e, Vec3::Zero(), Vec3::Zero(), Quat::Identity())));
}

struct NeesRun {
  double mean = 0;
  std::size_t n = 0;
};

NeesRun run_nees(EkfConfig cfg, double latency_s, double bump_m) {
  synth::DriveScript d;
  d.bump_amplitude_m = bump_m;
  d.roll_amplitude_rad = 0.03;
  d.standstill_s = 10.0;
  const Trajectory truth = synth::make_drive(d);
  const Calibration c = synth::default_calibration();
  Rng rng(51);
  synth::ImuSpec is;
  is.gyro_density = 0.03 * kPi / 180.0;
  is.accel_density = 60e-6 * kGravity;
  is.gyro_bias = Vec3(2e-4, -1.5e-4, 3e-4);
  is.accel_bias = Vec3(0.01, -0.01, 0.005);
  synth::RadarSpec rs;
  rs.points = 300;
  rs.doppler_sigma_mps = 0.03;
  rs.angle_sigma_rad = 0.01;
  rs.outlier_fraction = 0.1;
  rs.latency_s = latency_s;
  const auto imu = synth::make_imu(truth, c, is, rng);
  const auto scans = synth::make_scans(truth, c, rs, rng);
  RadarInertialEkf f(cfg);
  const auto est = synth::replay(f, c, imu, scans);
  NeesRun r;
  for (const OdometryEstimate& e : est) {
    const TrajectoryState x = truth.state(e.t);
    const double v = nees(e, x.p_W, x.v_W, x.q_W_B);
    EXPECT_TRUE(std::isfinite(v));
    r.mean += v;
    ++r.n;
  }
  r.mean /= static_cast<double>(r.n);
  return r;
}

// The filter told the IMU's true noise (×2 margin) and bias drift: mean NEES near its 9 DOF (a
// little below: REVE's sigma floor makes the radar updates conservative).
EkfConfig matched(EkfTiming t) {
  EkfConfig cfg;
  cfg.timing = t;
  cfg.accel_noise_density = 2 * 60e-6 * kGravity;
  cfg.gyro_noise_density_deg = 2 * 0.03;
  cfg.accel_bias_random_walk = 1e-4;
  cfg.gyro_bias_random_walk_deg = 1e-4;
  return cfg;
}

TEST(Nees, LagCompWithMatchedNoiseIsConsistentUnderLatency) {
  const NeesRun r = run_nees(matched(EkfTiming::kLagComp), 0.1, 0.05);
  EXPECT_GT(r.n, 500u);
  EXPECT_GT(r.mean, 3.0);
  EXPECT_LT(r.mean, 15.0);
}

TEST(Nees, DefaultEkfRioNoiseIsConservative) {
  EkfConfig cfg;
  cfg.timing = EkfTiming::kLagComp;
  const NeesRun r = run_nees(cfg, 0.1, 0.05);
  EXPECT_LT(r.mean, static_cast<double>(kNeesDof));
}

TEST(Nees, ArrivalTimingUnderLatencyIsOverconfident) {
  // Fusing 0.1 s old velocities as current on a bumpy drive: errors far beyond the covariance,
  // which is what NEES is in the report to show.
  const NeesRun r = run_nees(matched(EkfTiming::kArrival), 0.1, 0.05);
  EXPECT_GT(r.mean, 100.0);
}

}  // namespace
}  // namespace raydar
