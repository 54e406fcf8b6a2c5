// AHRS orientation output: the emulated product's error processes and the Mahony filter on the
// simulated raw IMU.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sensors/ahrs.hpp"
#include "sensors/imu.hpp"
#include "tests/support/imu_drives.hpp"
#include "sim/config.hpp"
#include "sim/so3.hpp"

namespace raydar {
namespace {


using test::preset_config;

Iso3 rig_mount() { return make_iso(test::euler_zyx(0.02, -0.01, 0.015), Vec3(0.6, 0.2, 1.1)); }

using test::drive_300s;

const Trajectory& mine_300s() {
  static const Trajectory t = test::mine_drive(300.0);
  return t;
}

// Heading error of an AHRS output: yaw of q_N_S · (q_N_W · q_W_S)⁻¹.
double heading_error(const Quat& q_N_S, const Quat& q_N_W, const Quat& q_W_S) {
  return so3::log(q_N_S * (q_N_W * q_W_S).conjugate()).z();
}

TEST(AhrsEmulated, IdealPresetOutputsTheTrueOrientation) {
  ImuSimulator imu(preset_config("ideal"), rig_mount(), 1);
  std::vector<ImuSample> s;
  std::vector<ImuTruth> truth;
  imu.generate_until(drive_300s(), 60.0, s, &truth);
  for (std::size_t k = 0; k < s.size(); ++k) {
    ASSERT_TRUE(s[k].has_orientation);
    ASSERT_LT(so3::angle(s[k].q_N_S * truth[k].q_W_S.conjugate()), 1e-12);
  }
}

TEST(AhrsEmulated, HeadingDriftOverAnHourIsTheConfiguredRate) {
  // Residual bias alone (ARW, bias wander and tilt off): ψ(1 h) = ±3° exactly.
  ImuConfig cfg = preset_config("xsens_mti30");
  auto& e = cfg.ahrs.emulated;
  e.heading_arw_rad_rts = 0.0;
  e.heading_bias_gm_sigma_rps = 0.0;
  e.tilt_sigma_rad = 0.0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    AhrsEmulator em(e, HeadingOrigin::kWorld, cfg.rate_hz, Rng::stream(seed, "imu").child(4));
    const Quat q_W_S = test::euler_zyx(0.8, 0.01, -0.02);
    const long n = static_cast<long>(3600.0 * cfg.rate_hz);
    Quat q = Quat::Identity();
    for (long k = 0; k <= n; ++k) q = em.update(q_W_S, Vec3(0, 0, kGravity));
    EXPECT_NEAR(std::abs(em.heading_error_rad()), 3.0 * kDeg, 1e-9);
    EXPECT_NEAR(heading_error(q, Quat::Identity(), q_W_S), em.heading_error_rad(), 1e-12);
  }
  // The drift's sign is drawn per run, with equal odds.
  int positive = 0;
  for (std::uint64_t seed = 0; seed < 1000; ++seed) {
    AhrsEmulator em(e, HeadingOrigin::kWorld, cfg.rate_hz, Rng::stream(seed, "imu").child(4));
    em.update(Quat::Identity(), Vec3(0, 0, kGravity));
    em.update(Quat::Identity(), Vec3(0, 0, kGravity));
    positive += em.heading_error_rad() > 0;
  }
  EXPECT_NEAR(positive, 500, 60);
}

TEST(AhrsEmulated, HeadingRandomWalkHasTheConfiguredAngleRandomWalk) {
  ImuConfig cfg = preset_config("xsens_mti30");
  auto e = cfg.ahrs.emulated;
  e.heading_drift_rps = 0.0;
  e.heading_bias_gm_sigma_rps = 0.0;
  AhrsEmulator em(e, HeadingOrigin::kWorld, cfg.rate_hz, Rng::stream(5, "imu"));
  const Quat q_W_S = Quat::Identity();
  // One-second increments over an hour: variance ARW²·1 s.
  double prev = 0.0, s2 = 0.0;
  const int per_s = static_cast<int>(cfg.rate_hz);
  em.update(q_W_S, Vec3(0, 0, kGravity));
  for (int sec = 0; sec < 3600; ++sec) {
    for (int i = 0; i < per_s; ++i) em.update(q_W_S, Vec3(0, 0, kGravity));
    const double d = em.heading_error_rad() - prev;
    prev = em.heading_error_rad();
    s2 += d * d;
  }
  const double arw_deg_per_rth = std::sqrt(s2 / 3600.0) / kDeg * 60.0;
  EXPECT_NEAR(arw_deg_per_rth, 1.8, 1.8 * 0.05);
}

TEST(AhrsEmulated, TiltLeansTowardsSustainedHorizontalAcceleration) {
  AhrsEmulatedConfig e;
  e.tilt_accel_gain = 1.0;  // a filter that fully trusts the accelerometer
  e.tilt_accel_time_s = 2.0;
  AhrsEmulator em(e, HeadingOrigin::kWorld, 100.0, Rng(3));
  const Quat q_W_S = test::euler_zyx(0.3, 0.0, 0.0);
  const Vec3 f_W(1.5, -0.7, kGravity);  // sustained acceleration of 1.66 m/s²
  Quat q;
  for (int k = 0; k < 100 * 60; ++k) q = em.update(q_W_S, f_W);
  // The AHRS's "up", mapped into W by the truth, is the specific-force direction.
  const Vec3 up_W = q_W_S * (q.conjugate() * Vec3::UnitZ());
  EXPECT_LT((up_W - f_W.normalized()).norm(), 1e-9);
  EXPECT_NEAR(tilt_error(q, q_W_S), std::atan2(f_W.head<2>().norm(), kGravity), 1e-9);

  e.tilt_accel_gain = 0.1;
  AhrsEmulator partial(e, HeadingOrigin::kWorld, 100.0, Rng(3));
  partial.update(q_W_S, Vec3(0, 0, kGravity));
  for (int k = 0; k < 100 * 60; ++k) q = partial.update(q_W_S, f_W);
  EXPECT_NEAR(tilt_error(q, q_W_S), 0.1 * std::atan2(f_W.head<2>().norm(), kGravity), 1e-6);
}

TEST(AhrsEmulated, RollPitchErrorHasTheConfiguredSigma) {
  AhrsEmulatedConfig e;
  e.tilt_sigma_rad = 0.2 * kDeg;
  e.tilt_time_s = 5.0;
  AhrsEmulator em(e, HeadingOrigin::kWorld, 100.0, Rng::stream(8, "imu"));
  double s2 = 0;
  const int n = 100 * 5000;  // 1000 correlation times
  for (int k = 0; k < n; ++k) {
    em.update(Quat::Identity(), Vec3(0, 0, kGravity));
    s2 += em.tilt_error_W().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2 / (2.0 * n)) / (0.2 * kDeg), 1.0, 0.07);
}

TEST(AhrsEmulated, HeadingOriginStartZeroesTheFirstYaw) {
  ImuConfig cfg = preset_config("ideal");
  cfg.ahrs.heading_origin = HeadingOrigin::kStart;
  ImuSimulator imu(cfg, rig_mount(), 1);
  std::vector<ImuSample> s;
  std::vector<ImuTruth> truth;
  imu.generate_until(drive_300s(), 100.0, s, &truth);
  EXPECT_NEAR(yaw_of(s.front().q_N_S), 0.0, 1e-12);
  // Afterwards the output is the truth rotated by one constant yaw.
  const Quat q_N_W = imu.ahrs().emulator()->q_N_W();
  EXPECT_LT(so3::angle(s.back().q_N_S * (q_N_W * truth.back().q_W_S).conjugate()), 1e-12);
  EXPECT_GT(std::abs(yaw_of(q_N_W)), 0.1);
}

double tilt_stats_on_drive(const ImuConfig& cfg, std::uint64_t seed, double& max_deg) {
  ImuSimulator imu(cfg, rig_mount(), seed);
  std::vector<ImuSample> s;
  std::vector<ImuTruth> truth;
  const Trajectory& tr = mine_300s();
  imu.generate_until(tr, tr.t_end(), s, &truth);
  double s2 = 0;
  max_deg = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].t_meas < cfg.ahrs.filter.init_time_s) continue;
    const double e = tilt_error(s[k].q_N_S, truth[k].q_W_S) / kDeg;
    s2 += e * e;
    max_deg = std::max(max_deg, e);
    ++n;
  }
  return std::sqrt(s2 / n);
}

// MTi-30 dynamic roll/pitch accuracy: 0.5° typical, 2.0° maximum (MT0605P §4.3).
TEST(AhrsFilter, RollPitchErrorWithinDynamicAccuracyOnABumpyDrive) {
  ImuConfig cfg = preset_config("xsens_mti30");
  cfg.ahrs.mode = AhrsMode::kFilter;
  for (std::uint64_t seed : {1, 2}) {
    double max_deg;
    const double rms_deg = tilt_stats_on_drive(cfg, seed, max_deg);
    std::printf("filter tilt error, seed %d: rms %.3f deg, max %.3f deg\n", int(seed), rms_deg, max_deg);
    EXPECT_LT(rms_deg, 0.5);
    EXPECT_LT(max_deg, 2.0);
  }
}

TEST(AhrsEmulated, XsensPresetRollPitchErrorWithinDynamicAccuracyOnABumpyDrive) {
  const ImuConfig cfg = preset_config("xsens_mti30");
  double max_deg;
  const double rms_deg = tilt_stats_on_drive(cfg, 3, max_deg);
  std::printf("emulated tilt error: rms %.3f deg, max %.3f deg\n", rms_deg, max_deg);
  EXPECT_LT(rms_deg, 0.5);
  EXPECT_LT(max_deg, 2.0);
}

TEST(AhrsFilter, HeadingDriftsWithTheUncompensatedYawBias) {
  const Quat q_W_B = test::euler_zyx(0.5, 0.0, 0.0);
  const Trajectory tr = test::static_pose(62.0, q_W_B, Vec3::Zero());
  ImuConfig cfg = preset_config("ideal");
  cfg.ahrs.mode = AhrsMode::kFilter;
  cfg.ahrs.heading_origin = HeadingOrigin::kWorld;
  cfg.gyro.turn_on_bias = Vec3(0.0, 0.0, 1e-3);  // along S z = up
  for (bool static_init : {false, true}) {
    cfg.ahrs.filter.static_bias_init = static_init;
    ImuSimulator imu(cfg, Iso3::Identity(), 1);
    std::vector<ImuSample> s;
    imu.generate_until(tr, 61.0, s);
    const double drift = yaw_of(s.back().q_N_S) - yaw_of(s.front().q_N_S);
    const double elapsed = s.back().t_meas - s.front().t_meas;
    if (static_init) {
      EXPECT_NEAR(drift, 0.0, 1e-9) << "the standstill alignment measured the bias";
      EXPECT_NEAR(imu.ahrs().filter()->gyro_bias_rps().z(), 1e-3, 1e-12);
    } else {
      EXPECT_NEAR(drift, 1e-3 * elapsed, 1e-6) << "vertical bias is unobservable from gravity";
    }
  }
}

TEST(AhrsFilter, EstimatesTheHorizontalGyroBiasFromGravity) {
  const Quat q_W_B = test::euler_zyx(-1.0, 0.03, 0.05);
  const Trajectory tr = test::static_pose(900.0, q_W_B, Vec3::Zero(), 10.0);
  ImuConfig cfg = preset_config("xsens_mti30");
  cfg.rate_hz = 100.0;
  cfg.ahrs.mode = AhrsMode::kFilter;
  cfg.ahrs.filter.static_bias_init = false;
  cfg.gyro.turn_on_bias_sigma = 0.0;
  cfg.gyro.turn_on_bias = Vec3(2e-3, -1.5e-3, 1e-3);
  cfg.gyro.bias_gm_sigma = 0.0;
  cfg.gyro.random_walk = 0.0;
  cfg.accel.turn_on_bias_sigma = 0.0;  // an accelerometer bias would tilt the levelled attitude
  ImuSimulator imu(cfg, Iso3::Identity(), 4);
  std::vector<ImuSample> s;
  std::vector<ImuTruth> truth;
  imu.generate_until(tr, 900.0, s, &truth);
  // Compare the bias components perpendicular to "up" in S (the observable ones).
  const Vec3 up_S = truth.back().q_W_S.conjugate() * Vec3::UnitZ();
  const Vec3 err = imu.ahrs().filter()->gyro_bias_rps() - truth.back().gyro_bias_rps;
  const Vec3 err_h = err - err.dot(up_S) * up_S;
  EXPECT_LT(err_h.norm(), 0.1 * 2.5e-3);
  // With the bias learnt, the levelled attitude meets the MTi-30's 0.2° static roll/pitch spec:
  // RMS over the last 450 s (one sample's error is itself noisy, ~0.1° RMS over seeds).
  double sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t i = s.size() / 2; i < s.size(); ++i, ++n) {
    const double e = tilt_error(s[i].q_N_S, truth[i].q_W_S);
    sum2 += e * e;
  }
  EXPECT_LT(std::sqrt(sum2 / static_cast<double>(n)), 0.2 * kDeg);
}

TEST(AhrsMode, NoneLeavesOrientationUnset) {
  ImuConfig cfg = preset_config("xsens_mti30");
  cfg.ahrs.mode = AhrsMode::kNone;
  ImuSimulator imu(cfg, rig_mount(), 1);
  std::vector<ImuSample> s;
  imu.generate_until(drive_300s(), 5.0, s);
  ASSERT_FALSE(s.empty());
  for (const auto& x : s) EXPECT_FALSE(x.has_orientation);
}

}  // namespace
}  // namespace raydar
