#include "odometry/ekf.hpp"
#include "odometry/doppler_methods.hpp"
#include "odometry/nees.hpp"

#include <gtest/gtest.h>

#include "tests/support/odometry_synthetic.hpp"

namespace raydar {
namespace {

struct Stream {
  synth::DriveScript script;
  Trajectory truth;
  Calibration calib = synth::default_calibration();
  std::vector<ImuSample> imu;
  std::vector<RadarScan> scans;
};

// Ideal (noise-free) or Hugin/Xsens-like streams over the scripted drive.
Stream make_stream(bool noisy, double latency_s, double bump_m = 0.08, std::uint64_t seed = 31) {
  Stream s;
  s.script.bump_amplitude_m = bump_m;
  s.script.roll_amplitude_rad = 0.03;
  s.truth = synth::make_drive(s.script);
  Rng rng(seed);
  synth::ImuSpec is;
  synth::RadarSpec rs;
  rs.points = 300;
  rs.latency_s = latency_s;
  if (noisy) {
    is.gyro_density = 0.03 * kPi / 180.0;  // Xsens MTi-30
    is.accel_density = 60e-6 * kGravity;
    is.gyro_bias = Vec3(2e-4, -1.5e-4, 3e-4);
    is.accel_bias = Vec3(0.01, -0.01, 0.005);
    rs.doppler_sigma_mps = 0.03;
    rs.angle_sigma_rad = 0.01;
    rs.outlier_fraction = 0.1;
  }
  s.imu = synth::make_imu(s.truth, s.calib, is, rng);
  s.scans = synth::make_scans(s.truth, s.calib, rs, rng);
  return s;
}

EkfConfig config(EkfTiming timing) {
  EkfConfig c;
  c.timing = timing;
  return c;
}

struct RunResult {
  std::vector<OdometryEstimate> est;
  std::vector<double> err;
  double path_m = 0;
  EkfStats stats;
};

RunResult run(const Stream& s, EkfConfig cfg) {
  RadarInertialEkf f(cfg);
  RunResult r;
  r.est = synth::replay(f, s.calib, s.imu, s.scans);
  r.err = synth::position_errors(r.est, s.truth, Iso3::Identity());
  r.path_m = synth::path_length(s.truth, r.est.front().t, r.est.back().t);
  r.stats = f.stats();
  return r;
}

TEST(Ekf, ChiSquareGateMatchesTable) {
  EXPECT_NEAR(chi2_3dof_quantile(0.95), 7.8147, 1e-4);
  EXPECT_NEAR(chi2_3dof_quantile(0.75), 4.1083, 1e-4);
  EXPECT_NEAR(chi2_3dof_quantile(0.99), 11.3449, 1e-4);
}

NavState random_state(Rng& rng) {
  NavState x;
  x.p_W = Vec3(rng.normal(), rng.normal(), rng.normal());
  x.v_W = Vec3(5 + rng.normal(), rng.normal(), 0.3 * rng.normal());
  x.q_W_S = so3::exp(Vec3(0.3 * rng.normal(), 0.3 * rng.normal(), 2 * rng.normal()));
  x.b_a = 0.05 * Vec3(rng.normal(), rng.normal(), rng.normal());
  x.b_g = 0.01 * Vec3(rng.normal(), rng.normal(), rng.normal());
  const Calibration c = synth::default_calibration();
  const Iso3 T_S_R = c.T_B_imu.inverse() * c.T_B_radar;
  x.t_S_R = T_S_R.translation() + 0.05 * Vec3(rng.normal(), rng.normal(), rng.normal());
  x.q_S_R = (so3::exp(0.02 * Vec3(rng.normal(), rng.normal(), rng.normal())) * Quat(T_S_R.linear())).normalized();
  return x;
}

NavState perturbed(NavState x, const VecE& d) {
  x.p_W += d.segment<3>(0);
  x.v_W += d.segment<3>(3);
  x.q_W_S = (so3::exp(d.segment<3>(6)) * x.q_W_S).normalized();
  x.b_a += d.segment<3>(9);
  x.b_g += d.segment<3>(12);
  x.t_S_R += d.segment<3>(15);
  x.q_S_R = (so3::exp(d.segment<3>(18)) * x.q_S_R).normalized();
  return x;
}

VecE difference(const NavState& a, const NavState& b) {  // a ⊖ b in the filter's error convention
  VecE d;
  d.segment<3>(0) = a.p_W - b.p_W;
  d.segment<3>(3) = a.v_W - b.v_W;
  d.segment<3>(6) = so3::log(a.q_W_S * b.q_W_S.conjugate());
  d.segment<3>(9) = a.b_a - b.b_a;
  d.segment<3>(12) = a.b_g - b.b_g;
  d.segment<3>(15) = a.t_S_R - b.t_S_R;
  d.segment<3>(18) = so3::log(a.q_S_R * b.q_S_R.conjugate());
  return d;
}

TEST(Ekf, RadarVelocityJacobianMatchesFiniteDifferences) {
  Rng rng(41);
  for (int trial = 0; trial < 10; ++trial) {
    const NavState x = random_state(rng);
    const Vec3 gyro(0.3 * rng.normal(), 0.3 * rng.normal(), 0.5 * rng.normal());
    for (bool use_gyro : {true, false}) {
      const RadarVelocityPrediction p = predict_radar_velocity(x, gyro, use_gyro);
      const double h = 1e-6;
      for (int k = 0; k < kErrorStates; ++k) {  // the extrinsic's six columns included
        VecE d = VecE::Zero();
        d(k) = h;
        const Vec3 fd = (predict_radar_velocity(perturbed(x, d), gyro, use_gyro).v_R -
                         predict_radar_velocity(perturbed(x, -d), gyro, use_gyro).v_R) / (2 * h);
        EXPECT_LT((fd - p.H.col(k)).norm(), 1e-7) << "state " << k << (use_gyro ? "" : " without the gyro");
      }
      // The gyro-bias block is +R_R_S [t_S_R]× (ekf-rio's updateRadarEgoVelocity has the opposite sign).
      const Mat3 R_R_S = x.q_S_R.toRotationMatrix().transpose();
      if (use_gyro) {
        EXPECT_LT((p.H.block<3, 3>(0, 12) - R_R_S * so3::hat(x.t_S_R)).norm(), 1e-12);
      }
    }
  }
}

// The estimate the metrics score is the body origin's, not the IMU's: its covariance must be the
// filter's carried through the lever arm (position and, turning, velocity) and the mount rotation.
// The NEES (odometry/nees.cpp) forms world-frame δp, δv and the left δθ = Log(R R̂ᵀ); so does this.
TEST(Ekf, BodyEstimateCovarianceIsTheFilterCovarianceCarriedByFiniteDifferences) {
  Rng rng(43);
  for (int trial = 0; trial < 10; ++trial) {
    const NavState x = random_state(rng);
    const Vec3 gyro(0.3 * rng.normal(), 0.3 * rng.normal(), 0.5 * rng.normal());
    Iso3 T_S_B = Iso3::Identity();
    T_S_B.linear() = so3::exp(Vec3(0.2 * rng.normal(), 0.2 * rng.normal(), rng.normal())).toRotationMatrix();
    T_S_B.translation() = Vec3(1.2 * rng.normal(), 0.5 * rng.normal(), 0.8 * rng.normal());
    Eigen::Matrix<double, kErrorStates, kErrorStates> A;
    for (int i = 0; i < kErrorStates; ++i)
      for (int j = 0; j < kErrorStates; ++j) A(i, j) = 0.1 * rng.normal();
    const MatE P = A * A.transpose() + 1e-3 * MatE::Identity();
    const OdometryEstimate e = body_estimate(x, P, gyro, T_S_B);
    // The nominal values: the body origin at the lever arm, moving with ω × lever, its attitude.
    const Mat3 R = x.q_W_S.toRotationMatrix();
    EXPECT_LT((e.p_W - (x.p_W + R * T_S_B.translation())).norm(), 1e-12);
    EXPECT_LT((e.v_W - (x.v_W + R * (gyro - x.b_g).cross(T_S_B.translation()))).norm(), 1e-12);
    EXPECT_LT(so3::angle(e.q_W_B.conjugate() * (x.q_W_S * Quat(T_S_B.linear()))), 1e-12);
    // J by central differences of the three outputs over every error state.
    Eigen::Matrix<double, 9, kErrorStates> J;
    const double h = 1e-6;
    for (int k = 0; k < kErrorStates; ++k) {
      VecE d = VecE::Zero();
      d(k) = h;
      const OdometryEstimate ep = body_estimate(perturbed(x, d), P, gyro, T_S_B);
      const OdometryEstimate em = body_estimate(perturbed(x, -d), P, gyro, T_S_B);
      J.block<3, 1>(0, k) = (ep.p_W - em.p_W) / (2 * h);
      J.block<3, 1>(3, k) = (ep.v_W - em.v_W) / (2 * h);
      J.block<3, 1>(6, k) = so3::log(ep.q_W_B * em.q_W_B.conjugate()) / (2 * h);
    }
    const Eigen::Matrix<double, 9, 9> P_fd = J * P * J.transpose();
    EXPECT_LT((e.P - P_fd).norm(), 1e-6 * P_fd.norm()) << "trial " << trial;
  }
}

TEST(Ekf, PropagationJacobianMatchesFiniteDifferences) {
  Rng rng(42);
  EkfConfig cfg;
  for (int trial = 0; trial < 5; ++trial) {
    const NavState x0 = random_state(rng);
    ImuSample a, b;
    a.stamp = 1.0;
    b.stamp = 1.0025;
    a.gyro_rps = Vec3(0.2, -0.3, 0.5);
    b.gyro_rps = Vec3(0.25, -0.2, 0.45);
    a.accel_mps2 = Vec3(1.0, 0.5, 9.9);
    b.accel_mps2 = Vec3(1.2, 0.4, 9.7);
    NavState x1 = x0;
    MatE P = MatE::Identity(), Phi;
    ekf_propagate(x1, P, a, b, cfg, kGravity, &Phi);
    // Error-state transition: the propagated difference of two nearby states is Φ δx₀ to first
    // order (plus the O(dt²·|ω|) terms a truncated Φ leaves out).
    for (int k = 0; k < kErrorStates; ++k) {
      const double h = 1e-5;
      VecE d = VecE::Zero();
      d(k) = h;
      NavState xp = perturbed(x0, d), xm = perturbed(x0, -d);
      MatE Pd = MatE::Identity();
      ekf_propagate(xp, Pd, a, b, cfg, kGravity);
      ekf_propagate(xm, Pd, a, b, cfg, kGravity);
      const VecE fd = (difference(xp, x1) - difference(xm, x1)) / (2 * h);
      EXPECT_LT((fd - Phi.col(k)).norm(), 2e-5 * std::max(1.0, Phi.col(k).norm())) << "state " << k;
    }
  }
}

TEST(Ekf, StaticInitRecoversRollPitchAndGyroBias) {
  synth::DriveScript d;
  d.grade = 0.1;  // parked on a 10 % ramp
  d.standstill_s = 12.0;
  const Trajectory truth = synth::make_drive(d);
  const Calibration c = synth::default_calibration();
  synth::ImuSpec is;
  is.gyro_bias = Vec3(1e-3, -2e-3, 3e-3);
  Rng rng(43);
  const auto imu = synth::make_imu(truth, c, is, rng);
  RadarInertialEkf f(EkfConfig{});
  f.set_calibration(c);
  std::size_t i = 0;
  while (!f.initialized()) f.add_imu(imu[i++]);
  EXPECT_NEAR(f.state().t, 10.0, 1e-9);  // T_init
  const Quat q_W_S = truth.pose(f.state().t).q_W_B * Quat(c.T_B_imu.linear());
  EXPECT_LT(so3::angle(q_W_S * f.state().q_W_S.conjugate()), 1e-9);
  EXPECT_LT((f.state().b_g - is.gyro_bias).norm(), 1e-12);
  EXPECT_LT(f.estimate().p_W.norm(), 1e-12);  // the body origin starts at the world origin
}

// Noisy Doppler on a long standstill: the fits of still scans exceed init_motion_speed_mps by noise
// alone, but not significantly, so the gyro bias is still averaged over T_init; a real drive-off
// after a short standstill still ends it early.
TEST(Ekf, DopplerNoiseAloneDoesNotEndTheStandstillEarly) {
  for (double standstill_s : {15.0, 3.0}) {
    synth::DriveScript d;
    d.standstill_s = standstill_s;
    const Trajectory truth = synth::make_drive(d);
    const Calibration c = synth::default_calibration();
    Rng rng(44);
    synth::RadarSpec rs;
    rs.points = 3000;
    rs.doppler_sigma_mps = 0.5;
    const auto imu = synth::make_imu(truth, c, synth::ImuSpec{}, rng);
    const auto scans = synth::make_scans(truth, c, rs, rng);
    double fastest_still = 0.0;
    for (const RadarScan& sc : scans) {
      if (sc.t_meas > standstill_s - 0.5) break;
      Rng r(1);
      fastest_still = std::max(fastest_still, estimate_ego_velocity(sc, EgoVelocityConfig{}, r).v_R.norm());
    }
    RadarInertialEkf f(EkfConfig{});
    const auto est = synth::replay(f, c, imu, scans);
    ASSERT_FALSE(est.empty());
    if (standstill_s > 10.0) {
      EXPECT_GT(fastest_still, EkfConfig{}.init_motion_speed_mps) << "the still fits must cross the speed threshold";
      EXPECT_GE(est.front().t, imu.front().stamp + EkfConfig{}.init_duration_s - 0.1) << "ended at " << est.front().t;
    } else {
      EXPECT_LT(est.front().t, standstill_s + 1.0) << "a drive-off must end a short standstill";
    }
  }
}

// With ideal sensors the EKF's only errors are discretisation: the strapdown's (trapezoidal rates
// and forces between 400 Hz samples: velocity error per step ≤ h³/12·max|ä| ≈ 1e-9 m/s, position
// far below a micrometre over the drive). REVE's own zero-velocity output (v = 0 while 75 % of
// |v_d| are below 5 cm/s) would add its quantisation while the truth creeps during the ramps'
// first and last ~0.35 s; the refit of a still scan (zero_velocity_refit, the default) measures
// that creep, so the 0.2 mm holds with the standstill detection on.
TEST(Ekf, IdealSensorsEndWithinDiscretisationBound) {
  const Stream s = make_stream(false, 0.0);
  for (EkfTiming t : {EkfTiming::kArrival, EkfTiming::kStamp, EkfTiming::kLagComp}) {
    const RunResult r = run(s, config(t));
    ASSERT_GT(r.path_m, 140.0);
    EXPECT_LT(*std::max_element(r.err.begin(), r.err.end()), 2e-4) << to_string(t);
    EXPECT_EQ(r.stats.rejected, 0u);
    // REVE's hard zero: the creep it hides costs more than the bound.
    EkfConfig c = config(t);
    c.ego.zero_velocity_refit = false;
    const RunResult reve = run(s, c);
    EXPECT_GT(*std::max_element(reve.err.begin(), reve.err.end()), 2e-4) << to_string(t);
  }
}

TEST(Ekf, LagCompBeatsArrivalTimingWithLatencyOnBumps) {
  const Stream s = make_stream(true, 0.1, 0.05);
  const RunResult arrival = run(s, config(EkfTiming::kArrival));
  const RunResult stamp = run(s, config(EkfTiming::kStamp));
  const RunResult lag = run(s, config(EkfTiming::kLagComp));
  const double a = synth::rms(arrival.err), st = synth::rms(stamp.err), l = synth::rms(lag.err);
  EXPECT_LT(l, 0.5 * a) << "lagcomp " << l << " arrival " << a;
  // lagcomp reaches what a trigger-exact clone would give, without a trigger.
  EXPECT_NEAR(l, st, 0.1 * st);
  EXPECT_LT(lag.stats.rejected, 5u);
}

TEST(Ekf, LagCompEqualsArrivalTimingWithoutLatency) {
  const Stream s = make_stream(true, 0.0);
  const RunResult arrival = run(s, config(EkfTiming::kArrival));
  const RunResult lag = run(s, config(EkfTiming::kLagComp));
  ASSERT_EQ(arrival.est.size(), lag.est.size());
  for (std::size_t k = 0; k < lag.est.size(); ++k) {
    ASSERT_EQ(arrival.est[k].t, lag.est[k].t);
    ASSERT_LT((arrival.est[k].p_W - lag.est[k].p_W).norm(), 1e-9) << k;
  }
}

TEST(Ekf, GateRejectsAnAbsurdScanAndRecovers) {
  Stream s = make_stream(true, 0.0);
  const RunResult clean = run(s, config(EkfTiming::kLagComp));
  // One scan in the middle claims 30 m/s backwards (every point consistent with it).
  const std::size_t bad = s.scans.size() / 2;
  for (RadarPoint& p : s.scans[bad].points) {
    const Vec3 u = Vec3(p.x, p.y, p.z).normalized();
    p.doppler = static_cast<float>(-u.dot(Vec3(-30.0, 0.0, 0.0)));
  }
  const RunResult r = run(s, config(EkfTiming::kLagComp));
  EXPECT_EQ(r.stats.rejected, clean.stats.rejected + 1);
  const std::size_t k = bad - (s.scans.size() - r.est.size());  // estimates start at init
  EXPECT_FALSE(r.est[k].fresh);
  EXPECT_TRUE(r.est[k + 1].fresh);
  // One missing update changes the trajectory only slightly.
  EXPECT_LT(std::abs(synth::rms(r.err) - synth::rms(clean.err)), 0.02);
  // Ungated, the same scan would wreck the estimate.
  EkfConfig open = config(EkfTiming::kLagComp);
  open.outlier_percentile = 0.0;
  const RunResult u = run(s, open);
  EXPECT_GT(*std::max_element(u.err.begin(), u.err.end()), 0.5);
}

TEST(Ekf, RejectionStreakReacquires) {
  // An IMU glitch (1 s of +3 m/s² on one axis) throws the filter's velocity off; then every correct
  // scan fails the gate. After max_consecutive_rejections the filter fuses ungated and is back;
  // with the streak rule disabled it stays locked out.
  Stream s = make_stream(false, 0.0);
  const double t0 = 0.5 * (s.truth.t_begin() + s.truth.t_end());
  for (ImuSample& m : s.imu)
    if (m.stamp > t0 && m.stamp < t0 + 1.0) m.accel_mps2.y() += 3.0;
  EkfConfig cfg = config(EkfTiming::kArrival);
  cfg.max_consecutive_rejections = 4;
  const RunResult r = run(s, cfg);
  EXPECT_GE(r.stats.forced, 1u);
  cfg.max_consecutive_rejections = 1000000;
  const RunResult locked = run(s, cfg);
  EXPECT_EQ(locked.stats.forced, 0u);
  EXPECT_GT(locked.err.back(), 5.0 * r.err.back());
  EXPECT_LT(r.err.back(), 0.5);
}

// ekf-rio's online extrinsic: the filter is given a radar mount 0.5° off in yaw and 0.3° in pitch
// and a lever arm 3 cm off; with the extrinsic states (initial σ at the error's size) it learns
// them from the Doppler residuals of the weaving, bumping drive and keeps the trajectory closer.
// Ideal IMU and radar: with the noisy streams the gyro-bias heading drift (−0.85° at the end) and
// the wrong mount's sideslip (+0.5°) partly cancel, and correcting the mount exposes the drift.
TEST(Ekf, OnlineExtrinsicLearnsAWrongRadarMountAndLeverArm) {
  const Stream s = make_stream(false, 0.0);
  const Iso3 T_S_R_true = s.calib.T_B_imu.inverse() * s.calib.T_B_radar;
  Calibration wrong = s.calib;
  const Mat3 mount_error = (so3::exp(Vec3(0.0, 0.3 * kDeg, 0.5 * kDeg))).toRotationMatrix();
  const Mat3 R_B_S = s.calib.T_B_imu.linear();
  wrong.T_B_radar.linear() = R_B_S * mount_error * T_S_R_true.linear();
  wrong.T_B_radar.translation() += R_B_S * Vec3(0.02, -0.02, 0.01);
  auto run_with = [&](bool estimate, double* angle_error_deg, double* lever_error_m) {
    EkfConfig cfg = config(EkfTiming::kArrival);
    cfg.estimate_radar_extrinsic = estimate;
    cfg.sigma0_radar_mount_deg = 0.5;
    cfg.sigma0_radar_lever_arm_m = 0.03;
    RadarInertialEkf f(cfg);
    const auto est = synth::replay(f, wrong, s.imu, s.scans);
    *angle_error_deg = so3::log(f.state().q_S_R * Quat(T_S_R_true.linear()).conjugate()).norm() / kDeg;
    *lever_error_m = (f.state().t_S_R - T_S_R_true.translation()).norm();
    return synth::rms(synth::position_errors(est, s.truth, Iso3::Identity()));
  };
  double angle_fixed = 0, lever_fixed = 0, angle_learned = 0, lever_learned = 0;
  const double rms_fixed = run_with(false, &angle_fixed, &lever_fixed);
  const double rms_learned = run_with(true, &angle_learned, &lever_learned);
  EXPECT_NEAR(angle_fixed, std::hypot(0.3, 0.5), 1e-6);  // not estimated: the given mount stays
  // Measured: mount 0.58° → 0.064°, lever arm 3 cm → 0.6 cm, position RMS 0.77 → 0.12 m.
  EXPECT_LT(angle_learned, 0.2 * angle_fixed) << "mount error left " << angle_learned << "°";
  EXPECT_LT(lever_learned, 0.5 * lever_fixed) << "lever-arm error left " << lever_learned << " m";
  EXPECT_LT(rms_learned, 0.3 * rms_fixed) << "position RMS with " << rms_learned << " m, without " << rms_fixed << " m";
}

TEST(Ekf, ScanWithTooFewPointsIsSkippedNotFatal) {
  Stream s = make_stream(true, 0.0);
  const std::size_t bad = s.scans.size() / 2;
  s.scans[bad].points.resize(2);
  s.scans[bad + 1].points.clear();
  RunResult r;
  EXPECT_NO_THROW(r = run(s, config(EkfTiming::kLagComp)));
  EXPECT_EQ(r.stats.ego_failed, 2u);
  const std::size_t k = bad - (s.scans.size() - r.est.size());
  EXPECT_FALSE(r.est[k].fresh);
  EXPECT_FALSE(r.est[k + 1].fresh);
  EXPECT_TRUE(r.est[k + 2].fresh);
  EXPECT_LT(r.err.back(), 0.01 * r.path_m);
}

TEST(Ekf, DampenedVariantInflatesDopplerNoise) {
  const Stream s = make_stream(true, 0.0);
  const Config cfg = Config::from_string("odometry: { ekf: {}, ekf_dampened: {} }", "test.yaml");
  const EkfConfig plain = parse_ekf_config(cfg.root().section("odometry").section("ekf"), "ekf");
  const EkfConfig damp = parse_ekf_config(cfg.root().section("odometry").section("ekf_dampened"), "ekf_dampened");
  EXPECT_EQ(damp.measurement_sigma_scale, 5.0);
  EXPECT_EQ(damp.timing, EkfTiming::kArrival);
  RadarInertialEkf fa(plain), fb(damp);
  const auto a = synth::replay(fa, s.calib, s.imu, s.scans);
  const auto b = synth::replay(fb, s.calib, s.imu, s.scans);
  ASSERT_EQ(a.size(), b.size());
  // Same drive, weaker Doppler: larger velocity uncertainty, still on track.
  const double var_a = fa.covariance().block(3, 3, 3, 3).trace(), var_b = fb.covariance().block(3, 3, 3, 3).trace();
  EXPECT_GT(var_b, 4.0 * var_a);
  const double L = synth::path_length(s.truth, b.front().t, b.back().t);
  EXPECT_LT(synth::position_errors(b, s.truth, Iso3::Identity()).back(), 0.02 * L);
}

TEST(Ekf, FactoryReadsItsSectionAndRejectsBadValues) {
  const Config cfg = Config::from_string(
      "odometry:\n  ekf_lagcomp: { timing: stamp, history_s: 0.5, estimate_radar_extrinsic: true, sigma0_radar_mount_deg: 0.5, ego_velocity: { inlier_threshold_mps: 0.1, "
      "sigma_offset_mps: [0.01, 0.02, 0.03], use_odr: true, odr_min_speed_mps: 3, odr_direction_noise_scale_deg: 5, "
      "odr_covariance: errors_in_variables } }\n"
      "  ekf: { timing: sometimes }\n  imu_doppler: { integration: trapezoid }\n"
      "  ekf_dampened: { ego_velocity: { use_odr: true, odr_sigma_doppler_mps: 0 } }\n",
      "test.yaml");
  const ConfigNode od = cfg.root().section("odometry");
  const EkfConfig c = parse_ekf_config(od.section("ekf_lagcomp"), "ekf_lagcomp");
  EXPECT_EQ(c.id, "ekf_lagcomp");
  EXPECT_EQ(c.timing, EkfTiming::kStamp);
  EXPECT_EQ(c.history_s, 0.5);
  EXPECT_EQ(c.ego.inlier_threshold_mps, 0.1);
  EXPECT_EQ(c.ego.sigma_offset_mps, Vec3(0.01, 0.02, 0.03));
  EXPECT_TRUE(c.estimate_radar_extrinsic);
  EXPECT_EQ(c.sigma0_radar_mount_deg, 0.5);
  EXPECT_EQ(c.sigma0_radar_lever_arm_m, EkfConfig{}.sigma0_radar_lever_arm_m);
  EXPECT_FALSE(EkfConfig{}.estimate_radar_extrinsic);
  EXPECT_TRUE(c.ego.use_odr);
  EXPECT_EQ(c.ego.odr_min_speed_mps, 3.0);
  EXPECT_EQ(c.ego.odr_direction_noise_scale_deg, 5.0);
  EXPECT_EQ(c.ego.odr_direction_noise_offset_deg, EgoVelocityConfig{}.odr_direction_noise_offset_deg);
  EXPECT_EQ(c.ego.odr_covariance, EgoVelocityConfig::OdrCovariance::kErrorsInVariables);
  EXPECT_FALSE(EgoVelocityConfig{}.use_odr);
  EXPECT_EQ(EgoVelocityConfig{}.odr_covariance, EgoVelocityConfig::OdrCovariance::kOdrpack);
  try {
    parse_ekf_config(od.section("ekf_dampened"), "ekf_dampened");
    ADD_FAILURE() << "a zero ODR Doppler sigma was accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("odr_sigma_doppler_mps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_ekf_config(od.section("ekf"), "ekf"), UsageError);
  EXPECT_THROW(parse_ekf_config(od.section("ekf_lagcomp"), "ekf_fancy"), UsageError);
  const auto m = make_ekf(od.section("ekf_lagcomp"), 1, "ekf_lagcomp");
  EXPECT_EQ(m->id(), "ekf_lagcomp");
  EXPECT_TRUE(m->has_covariance());
  EXPECT_EQ(parse_imu_doppler_config(od.section("imu_doppler")).integration, ImuDopplerConfig::Integration::kTrapezoid);
  EXPECT_FALSE(make_imu_doppler(od.section("imu_doppler"), 1)->has_covariance());
}

}  // namespace
}  // namespace raydar
