// The raw IMU against exact truth: interval averages, lever arm, mount rotation, strapdown
// consistency, static readings, timing, determinism and chunked generation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sensors/imu.hpp"
#include "tests/support/imu_drives.hpp"
#include "sim/config.hpp"

namespace raydar {
namespace {

using test::curvy_drive;
using test::euler_zyx;
using test::sensor_truth;
using test::static_pose;
using test::strapdown;

using test::preset_config;

// A mount with a lever arm and a rotation, so that both enter every check.
Iso3 test_mount() {
  return make_iso(euler_zyx(0.4, -0.2, 2.9), Vec3(0.8, -0.35, 1.2));
}

using test::drive_300s;

double position_error_after_strapdown(const Trajectory& tr, const Iso3& T_B_S, double rate_hz, double duration_s) {
  ImuConfig cfg = preset_config("ideal");
  cfg.rate_hz = rate_hz;
  ImuSimulator imu(cfg, T_B_S, 1);
  std::vector<ImuSample> s;
  imu.generate_until(tr, tr.t_begin() + duration_s, s);
  const double T = 1.0 / rate_hz;
  const test::SensorNav start = sensor_truth(tr, T_B_S, s.front().t_meas - 0.5 * T);
  const test::SensorNav end = strapdown(s, start, T);
  const test::SensorNav ref = sensor_truth(tr, T_B_S, s.back().t_meas + 0.5 * T);
  EXPECT_NEAR(end.t, ref.t, 1e-9);
  return (end.p_W - ref.p_W).norm();
}

TEST(ImuWindow, AverageMatchesFineMidpointIntegral) {
  const Trajectory& tr = drive_300s();
  const Iso3 T_B_S = test_mount();
  for (double t : {10.0, 77.123, 150.05, 251.3}) {
    const double a = t - 1.25e-3, b = t + 1.25e-3;
    const ImuWindowTruth w = imu_window_average(tr, T_B_S, a, b);
    // Reference: the same integrand on 20 000 midpoint nodes (error ~1e-11 relative).
    const int n = 20000;
    Vec3 sw = Vec3::Zero(), sf = Vec3::Zero();
    const Vec3 r = T_B_S.translation();
    for (int i = 0; i < n; ++i) {
      const TrajectoryState s = tr.state(a + (i + 0.5) * (b - a) / n);
      sw += s.omega_B;
      sf += s.q_W_B.conjugate() * (s.a_W - gravity_W()) + s.alpha_B.cross(r) + s.omega_B.cross(s.omega_B.cross(r));
    }
    const Mat3 R_S_B = T_B_S.linear().transpose();
    EXPECT_LT((w.omega_S - R_S_B * sw / n).norm(), 1e-10);
    EXPECT_LT((w.f_S - R_S_B * sf / n).norm(), 1e-9);
  }
}

TEST(ImuWindow, SpecificForceEqualsSecondDerivativeOfSensorPointMinusGravity) {
  // Independent of the lever-arm formula: f_W = d²p_S/dt² − g from finite differences of positions.
  const Trajectory& tr = drive_300s();
  const Iso3 T_B_S = test_mount();
  // Stencils inside one spline segment (knots every 0.05 s), where the truth is smooth.
  for (double t : {42.025, 123.425, 200.025}) {
    const double h = 1e-3;
    auto p_S = [&](double tt) { return sensor_truth(tr, T_B_S, tt).p_W; };
    const Vec3 acc = (p_S(t + h) - 2.0 * p_S(t) + p_S(t - h)) / (h * h);
    const ImuWindowTruth w = imu_window_average(tr, T_B_S, t - 1e-6, t + 1e-6);
    const Vec3 f_W = sensor_truth(tr, T_B_S, t).q_W_S * w.f_S;
    EXPECT_LT((f_W - (acc - gravity_W())).norm(), 5e-5) << "t=" << t;
  }
}

// Derived bound (docs/IMU.md): the reference strapdown has local errors O(T⁵) in attitude and
// velocity, so position errors grow as C·T⁴·t²; for this drive C·T⁴ at 400 Hz gives ~1e-11 m/s²,
// i.e. ≤ 1 µm after 60 s and ≤ 10 µm after 300 s (the target was mm-level over a minute).
TEST(ImuStrapdown, IdealPresetReproducesTruthWithinMillimetresOverAMinute) {
  const double err = position_error_after_strapdown(drive_300s(), test_mount(), 400.0, 60.0);
  std::printf("strapdown 60 s at 400 Hz: position error %.3e m\n", err);
  EXPECT_LT(err, 1e-6);
}

TEST(ImuStrapdown, IdealPresetReproducesTruthOverFiveMinutesWithinDerivedBound) {
  const Trajectory& tr = drive_300s();
  const double span = tr.t_end() - tr.t_begin() - 0.01;
  const double e400 = position_error_after_strapdown(tr, test_mount(), 400.0, span);
  const double e200 = position_error_after_strapdown(tr, test_mount(), 200.0, span);
  std::printf("strapdown %.0f s: position error %.3e m at 400 Hz, %.3e m at 200 Hz\n", span, e400, e200);
  // The residual is integration error of a 4th-order scheme: halving the rate scales it by ~2⁴.
  EXPECT_GT(e200 / e400, 11.0) << "e200=" << e200 << " e400=" << e400;
  EXPECT_LT(e200 / e400, 23.0) << "e200=" << e200 << " e400=" << e400;
  EXPECT_LT(e400, 1e-5);
}

TEST(ImuStatic, AccelMeanIsPlusGAlongBodyUpRotatedByMount) {
  const Quat q_W_B = euler_zyx(1.1, 0.05, -0.08);  // a tilted, parked vehicle
  const Trajectory tr = static_pose(20.0, q_W_B, Vec3(3, 4, 5));
  ImuConfig cfg = preset_config("xsens_mti30");
  cfg.accel.turn_on_bias_sigma = 0.0;  // isolate the gravity reading from the bias
  cfg.accel.bias_gm_sigma = 0.0;
  cfg.accel.random_walk = 0.0;
  cfg.accel.scale_factor_sigma_ppm = 0.0;
  cfg.accel.misalignment_sigma_rad = 0.0;
  const Iso3 T_B_S = test_mount();
  ImuSimulator imu(cfg, T_B_S, 7);
  std::vector<ImuSample> s;
  imu.generate_until(tr, 20.0, s);
  Vec3 mean = Vec3::Zero();
  for (const auto& x : s) mean += x.accel_mps2;
  mean /= static_cast<double>(s.size());
  const Vec3 expected = (q_W_B * Quat(T_B_S.linear())).conjugate() * Vec3(0, 0, kGravity);
  const double sigma_mean = cfg.accel.noise_density * std::sqrt(cfg.rate_hz) / std::sqrt(double(s.size()));
  EXPECT_LT((mean - expected).norm(), 5.0 * sigma_mean);
  EXPECT_NEAR(mean.norm(), kGravity, 5.0 * sigma_mean);
}

TEST(ImuStatic, GyroMeanIsTheTurnOnBias) {
  const Trajectory tr = static_pose(30.0, euler_zyx(-0.7, 0.02, 0.03), Vec3::Zero());
  ImuConfig cfg = preset_config("xsens_mti30");
  cfg.gyro.bias_gm_sigma = 0.0;
  cfg.gyro.random_walk = 0.0;
  cfg.gyro_g_sensitivity_sigma_rps_per_mps2 = 0.0;
  ImuSimulator imu(cfg, test_mount(), 11);
  std::vector<ImuSample> s;
  imu.generate_until(tr, 30.0, s);
  Vec3 mean = Vec3::Zero();
  for (const auto& x : s) mean += x.gyro_rps;
  mean /= static_cast<double>(s.size());
  const Vec3 b = imu.gyro_errors().turn_on_bias();
  EXPECT_GT(b.norm(), 1e-3);  // 0.2 °/s σ per axis: clearly non-zero
  const double sigma_mean = cfg.gyro.noise_density * std::sqrt(cfg.rate_hz) / std::sqrt(double(s.size()));
  EXPECT_LT((mean - b).norm(), 5.0 * sigma_mean);
}

TEST(ImuErrors, ScaleMisalignmentAndGSensitivityEnterAsGrovesModel) {
  const Trajectory& tr = drive_300s();
  ImuConfig cfg = preset_config("ideal");
  cfg.gyro.scale_factor_sigma_ppm = 2000;
  cfg.gyro.misalignment_sigma_rad = 1e-3;
  cfg.gyro_g_sensitivity_sigma_rps_per_mps2 = 1e-4;
  cfg.accel.scale_factor_sigma_ppm = 3000;
  cfg.accel.misalignment_sigma_rad = 2e-3;
  cfg.gyro.turn_on_bias = Vec3(0.01, -0.02, 0.03);
  ImuSimulator imu(cfg, test_mount(), 3);
  std::vector<ImuSample> s;
  std::vector<ImuTruth> truth;
  imu.generate_until(tr, 50.0, s, &truth);
  ASSERT_EQ(s.size(), truth.size());
  const Mat3 Mg = imu.gyro_errors().gain(), Ma = imu.accel_errors().gain(), G = imu.gyro_g_sensitivity();
  EXPECT_GT((Mg - Mat3::Identity()).norm(), 1e-3);
  EXPECT_GT((Ma - Mat3::Identity()).norm(), 1e-3);
  EXPECT_GT(G.norm(), 1e-5);
  for (std::size_t k = 0; k < s.size(); k += 97) {
    const Vec3 g_exp = Mg * truth[k].gyro_rps + cfg.gyro.turn_on_bias + G * truth[k].accel_mps2;
    EXPECT_LT((s[k].gyro_rps - g_exp).norm(), 1e-12);
    EXPECT_LT((s[k].accel_mps2 - Ma * truth[k].accel_mps2).norm(), 1e-12);
  }
}

TEST(ImuErrors, QuantisationCarriesResidualSoTheMeanIsUnbiased) {
  // A constant rate of 0.3 LSB would round to 0 every sample without the carried residual.
  const Trajectory tr = static_pose(10.0, Quat::Identity(), Vec3::Zero());
  ImuConfig cfg = preset_config("ideal");
  cfg.gyro.quantisation = 1e-3;
  cfg.gyro.turn_on_bias = Vec3(0.3e-3, -1.7e-3, 12.45e-3);
  ImuSimulator imu(cfg, Iso3::Identity(), 5);
  std::vector<ImuSample> s;
  imu.generate_until(tr, 10.0, s);
  Vec3 sum = Vec3::Zero();
  for (const auto& x : s) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::remainder(x.gyro_rps[i], 1e-3), 0.0, 1e-12);
    sum += x.gyro_rps;
  }
  // The accumulated output differs from the accumulated input by at most one LSB (the residual).
  EXPECT_LT((sum - cfg.gyro.turn_on_bias * double(s.size())).cwiseAbs().maxCoeff(), 1e-3 + 1e-12);
}

TEST(ImuErrors, SaturationClipsAtRange) {
  const Trajectory tr = static_pose(2.0, Quat::Identity(), Vec3::Zero());
  ImuConfig cfg = preset_config("ideal");
  cfg.accel.range = 5.0;  // below 1 g
  cfg.gyro.range = 0.1;
  cfg.gyro.turn_on_bias = Vec3(0.5, -0.5, 0.05);
  ImuSimulator imu(cfg, Iso3::Identity(), 5);
  std::vector<ImuSample> s;
  imu.generate_until(tr, 2.0, s);
  ASSERT_FALSE(s.empty());
  EXPECT_DOUBLE_EQ(s[10].accel_mps2.z(), 5.0);
  EXPECT_DOUBLE_EQ(s[10].gyro_rps.x(), 0.1);
  EXPECT_DOUBLE_EQ(s[10].gyro_rps.y(), -0.1);
  EXPECT_DOUBLE_EQ(s[10].gyro_rps.z(), 0.05);
}

TEST(ImuTiming, SamplesOnTheRateGridWithOffsetLatencyAndJitter) {
  const Trajectory tr = static_pose(10.0, Quat::Identity(), Vec3::Zero());
  ImuConfig cfg = preset_config("ideal");
  cfg.timing.stamp_offset_s = 0.003;
  cfg.timing.latency_s = 0.012;
  ImuSimulator imu(cfg, Iso3::Identity(), 5);
  std::vector<ImuSample> s;
  imu.generate_until(tr, 5.0, s);
  // First window [t − T/2, t + T/2] inside the truth [0, 10] s: t_meas = 2.5 ms … 5 s, 2000 samples.
  ASSERT_EQ(s.size(), 2000u);
  EXPECT_NEAR(s.front().t_meas, 0.0025, 1e-15);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR(s[k].t_meas, (k + 1) / 400.0, 1e-12);
    EXPECT_NEAR(s[k].stamp - s[k].t_meas, 0.003, 1e-12);
    EXPECT_NEAR(s[k].arrival - s[k].t_meas, 0.012, 1e-12);
  }
  cfg.timing.stamp_jitter_sigma_s = 1e-4;
  ImuSimulator jittery(cfg, Iso3::Identity(), 5);
  std::vector<ImuSample> j;
  jittery.generate_until(tr, 5.0, j);
  double sum = 0, sum2 = 0;
  for (const auto& x : j) {
    const double d = x.stamp - x.t_meas - 0.003;
    sum += d;
    sum2 += d * d;
  }
  const double n = double(j.size());
  EXPECT_NEAR(sum / n, 0.0, 5e-4 / std::sqrt(n) * 5);
  EXPECT_NEAR(std::sqrt(sum2 / n), 1e-4, 0.1e-4);
}

TEST(ImuDeterminism, SameSeedSameSamplesOtherSeedDiffers) {
  const Trajectory& tr = drive_300s();
  const ImuConfig cfg = preset_config("xsens_mti30");
  auto run = [&](std::uint64_t seed) {
    ImuSimulator imu(cfg, test_mount(), seed);
    std::vector<ImuSample> s;
    imu.generate_until(tr, 20.0, s);
    return s;
  };
  const auto a = run(42), b = run(42), c = run(43);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].gyro_rps, b[k].gyro_rps);
    ASSERT_EQ(a[k].accel_mps2, b[k].accel_mps2);
    ASSERT_EQ(a[k].q_N_S.coeffs(), b[k].q_N_S.coeffs());
  }
  EXPECT_NE(a[100].gyro_rps, c[100].gyro_rps);
}

TEST(ImuDeterminism, ChunkedGenerationEqualsOneCall) {
  const Trajectory& tr = drive_300s();
  for (const char* preset : {"xsens_mti30", "consumer_mems"}) {
    ImuConfig cfg = preset_config(preset);
    cfg.ahrs.mode = AhrsMode::kFilter;
    ImuSimulator one(cfg, test_mount(), 9), chunked(cfg, test_mount(), 9);
    std::vector<ImuSample> a, b;
    one.generate_until(tr, 30.0, a);
    for (double t = 0.37; t < 30.0; t += 1.713) chunked.generate_until(tr, t, b);
    chunked.generate_until(tr, 30.0, b);
    ASSERT_EQ(a.size(), b.size()) << preset;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].t_meas, b[k].t_meas);
      ASSERT_EQ(a[k].gyro_rps, b[k].gyro_rps);
      ASSERT_EQ(a[k].accel_mps2, b[k].accel_mps2);
      ASSERT_EQ(a[k].q_N_S.coeffs(), b[k].q_N_S.coeffs());
    }
  }
}

TEST(ImuDeterminism, SwitchingATermOffLeavesTheOtherTermsNumbersUnchanged) {
  const Trajectory tr = static_pose(5.0, Quat::Identity(), Vec3::Zero());
  ImuConfig cfg = preset_config("xsens_mti30");
  cfg.ahrs.mode = AhrsMode::kNone;
  ImuConfig no_walk = cfg;
  no_walk.gyro.random_walk = 0.0;
  no_walk.gyro.bias_gm_sigma = 0.0;
  ImuSimulator a(cfg, Iso3::Identity(), 1), b(no_walk, Iso3::Identity(), 1);
  std::vector<ImuSample> sa, sb;
  std::vector<ImuTruth> ta, tb;
  a.generate_until(tr, 5.0, sa, &ta);
  b.generate_until(tr, 5.0, sb, &tb);
  for (std::size_t k = 0; k < sa.size(); k += 50) {
    // Same white noise and turn-on bias: the outputs differ exactly by the bias difference.
    const Vec3 diff = (sa[k].gyro_rps - sb[k].gyro_rps) - (ta[k].gyro_bias_rps - tb[k].gyro_bias_rps);
    EXPECT_LT(diff.norm(), 1e-15);
    EXPECT_EQ(sa[k].accel_mps2, sb[k].accel_mps2);
  }
}

TEST(ImuInput, RejectsNonRigidMountAndTruthGaps) {
  const ImuConfig cfg = preset_config("ideal");
  Iso3 bad = Iso3::Identity();
  bad.linear() *= 1.1;
  EXPECT_THROW(ImuSimulator(cfg, bad, 1), UsageError);
  ImuSimulator imu(cfg, Iso3::Identity(), 1);
  std::vector<ImuSample> s;
  imu.generate_until(static_pose(10.0, Quat::Identity(), Vec3::Zero()), 4.0, s);
  // A later chunk of truth that does not reach back to the next sample's window start.
  PoseTrajectory late;
  for (int i = 0; i <= 10; ++i) late.push_back({5.0 + i, Vec3::Zero(), Quat::Identity()});
  EXPECT_THROW(imu.generate_until(Trajectory::fit(late), 12.0, s), UsageError);
  EXPECT_THROW(imu.generate_until(Trajectory(), 12.0, s), UsageError);
}

}  // namespace
}  // namespace raydar
