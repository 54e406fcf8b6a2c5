#include "odometry/imu_doppler.hpp"

#include <gtest/gtest.h>

#include "tests/support/odometry_synthetic.hpp"

namespace raydar {
namespace {

struct DopplerStream {
  synth::DriveScript script;
  Trajectory truth;
  Calibration calib = synth::default_calibration();
  std::vector<ImuSample> imu;
  std::vector<RadarScan> scans;
  explicit DopplerStream(double ahrs_yaw_offset = 0.0, int points = 200) {
    script.bump_amplitude_m = 0.08;
    script.roll_amplitude_rad = 0.03;
    truth = synth::make_drive(script);
    Rng rng(21);
    synth::ImuSpec is;
    is.ahrs_yaw_offset_rad = ahrs_yaw_offset;
    imu = synth::make_imu(truth, calib, is, rng);
    synth::RadarSpec rs;
    rs.points = points;
    scans = synth::make_scans(truth, calib, rs, rng);
  }
};

// Discretisation bound of IMU+Doppler with exact velocities at uniform scan times t_k (Δt):
// the constant-velocity sum Σ v_k Δt equals the trapezoid sum plus (Δt/2)(v_k − v_0) (it
// telescopes), and the trapezoid rule errs by at most Δt³/12 · max|v̈| per interval per axis.
// So after scan k:  |p̂_k − (p(t_k) − p(t_0))| ≤ (Δt/2)|v_k − v_0| + Σ_{intervals ≤ k} √3 Δt³/12 · J_i
// with J_i the largest jerk |ȧ| in interval i (measured on the truth), plus float32 rounding of
// the scan (≤ 1e-6 m/s per scan, integrated).
struct Bound {
  std::vector<double> trap;  // cumulative trapezoid bound at each scan
};
Bound trapezoid_bound(const Trajectory& tr, const std::vector<OdometryEstimate>& est) {
  Bound b;
  b.trap.push_back(0.0);
  for (std::size_t k = 1; k < est.size(); ++k) {
    const double t0 = est[k - 1].t, t1 = est[k].t, dt = t1 - t0;
    double J = 0.0;
    const int m = 20;
    Vec3 a_prev = tr.state(t0).a_W;
    for (int i = 1; i <= m; ++i) {
      const Vec3 a = tr.state(t0 + dt * i / m).a_W;
      J = std::max(J, (a - a_prev).norm() / (dt / m));
      a_prev = a;
    }
    b.trap.push_back(b.trap.back() + std::sqrt(3.0) * dt * dt * dt / 12.0 * J);
  }
  return b;
}

// The standstill detection stays on: a still scan's refit (zero_velocity_refit) measures the creep at
// the start of the ramp that REVE's v = 0 would hide (EgoVelocity.CreepingRadar…).
TEST(ImuDoppler, IdealSensorsStayWithinConstantVelocityDiscretisationBound) {
  const DopplerStream s;
  ImuDoppler m{ImuDopplerConfig{}};
  const auto est = synth::replay(m, s.calib, s.imu, s.scans);
  ASSERT_EQ(est.size(), s.scans.size());
  const Bound b = trapezoid_bound(s.truth, est);
  const Vec3 p0 = s.truth.pose(est.front().t).p_W;
  const Vec3 v0 = s.truth.state(est.front().t).v_W;
  double worst_ratio = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const TrajectoryState x = s.truth.state(est[k].t);
    const double dt = k > 0 ? est[k].t - est[k - 1].t : 0.0;
    const double bound = 0.5 * dt * (x.v_W - v0).norm() + b.trap[k] + 1e-6 * (est[k].t - est.front().t) + 1e-9;
    const double err = (est[k].p_W - (x.p_W - p0)).norm();
    ASSERT_LE(err, bound) << "scan " << k << " t=" << est[k].t;
    worst_ratio = std::max(worst_ratio, err / bound);
    ASSERT_LT(so3::angle(est[k].q_W_B * x.q_W_B.conjugate()), 1e-9);
    ASSERT_FALSE(est[k].has_covariance);
  }
  // The bound is tight where it matters: the lead term (Δt/2)|v_k − v_0| is reached, not 1000× off.
  EXPECT_GT(worst_ratio, 0.5);
  const double L = synth::path_length(s.truth, est.front().t, est.back().t);
  EXPECT_GT(L, 100.0);
  // Both ends at standstill: the lead term vanishes and the end error is the trapezoid term only.
  EXPECT_LT((est.back().p_W - (s.truth.pose(est.back().t).p_W - p0)).norm(), b.trap.back() + 1e-4);
}

TEST(ImuDoppler, TrapezoidIntegrationStaysWithinTrapezoidBound) {
  const DopplerStream s;
  ImuDopplerConfig cfg;
  cfg.integration = ImuDopplerConfig::Integration::kTrapezoid;
  ImuDoppler m(cfg);
  const auto est = synth::replay(m, s.calib, s.imu, s.scans);
  const Bound b = trapezoid_bound(s.truth, est);
  const Vec3 p0 = s.truth.pose(est.front().t).p_W;
  for (std::size_t k = 0; k < est.size(); ++k) {
    const double err = (est[k].p_W - (s.truth.pose(est[k].t).p_W - p0)).norm();
    ASSERT_LE(err, b.trap[k] + 1e-6 * (est[k].t - est.front().t) + 1e-9) << "scan " << k;
  }
}

TEST(ImuDoppler, WorldFrameIsTheAhrsNavigationFrame) {
  const double yaw = 0.7;
  const DopplerStream s(yaw);
  ImuDoppler m;
  const auto est = synth::replay(m, s.calib, s.imu, s.scans);
  const Quat q_W_N(Eigen::AngleAxisd(-yaw, Vec3::UnitZ()));
  const Vec3 p0 = s.truth.pose(est.front().t).p_W;
  const Bound b = trapezoid_bound(s.truth, est);
  const OdometryEstimate& e = est[est.size() / 2];
  const TrajectoryState x = s.truth.state(e.t);
  EXPECT_LT(so3::angle(q_W_N * e.q_W_B * x.q_W_B.conjugate()), 1e-9);
  EXPECT_LT((q_W_N * e.p_W - (x.p_W - p0)).norm(), 0.5 * (e.t - est[est.size() / 2 - 1].t) * x.v_W.norm() +
                                                        b.trap[est.size() / 2] + 1e-4);
  EXPECT_LT((q_W_N * e.v_W - x.v_W).norm(), 1e-5);
}

TEST(ImuDoppler, ScanWithTooFewPointsHoldsVelocityAndIsMarkedStale) {
  DopplerStream s;
  ImuDoppler ref;
  const auto good = synth::replay(ref, s.calib, s.imu, s.scans);
  const std::size_t bad = s.scans.size() / 2;
  s.scans[bad].points.resize(2);
  ImuDoppler m;
  std::vector<OdometryEstimate> est;
  EXPECT_NO_THROW(est = synth::replay(m, s.calib, s.imu, s.scans));
  ASSERT_EQ(est.size(), s.scans.size());
  EXPECT_FALSE(est[bad].fresh);
  EXPECT_TRUE(est[bad + 1].fresh);
  EXPECT_EQ(est[bad].v_W, est[bad - 1].v_W);
  EXPECT_EQ(m.failed_scans(), 1u);
  // Only the held interval differs: p̂ changes by exactly Δt (v_{k−1} − v_k).
  const double dt = est[bad].t - est[bad - 1].t;
  const Vec3 expect = dt * (good[bad - 1].v_W - good[bad].v_W);
  EXPECT_GT(expect.norm(), 1e-3);
  EXPECT_LT(((est.back().p_W - good.back().p_W) - expect).norm(), 1e-9);
}

TEST(ImuDoppler, IncrementBetweenScansMatchesTruthIncrement) {
  const DopplerStream s;
  ImuDoppler m;
  const auto est = synth::replay(m, s.calib, s.imu, s.scans);
  ASSERT_TRUE(m.pose().has_value());
  EXPECT_EQ(m.pose()->t, est.back().t);
  const double ta = est[est.size() - 5].t, tb = est[est.size() - 4].t;
  // Still in the history: the increment between two late scans is the truth's, to the
  // constant-velocity step error (Δt/2)|Δv| + rounding.
  const auto inc = m.increment(ta, tb);
  ASSERT_TRUE(inc.has_value());
  const Iso3 truth_inc = s.truth.pose(ta).T_W_B().inverse() * s.truth.pose(tb).T_W_B();
  EXPECT_LT(so3::angle(Quat(inc->linear()) * Quat(truth_inc.linear()).conjugate()), 1e-9);
  EXPECT_LT((inc->translation() - truth_inc.translation()).norm(), 0.02);
  EXPECT_FALSE(m.increment(-5.0, tb).has_value());
}

TEST(ImuDoppler, NoEstimateBeforeTheFirstAhrsSample) {
  const DopplerStream s;
  ImuDoppler m;
  m.set_calibration(s.calib);
  EXPECT_FALSE(m.add_radar(s.scans.front()).has_value());
}

}  // namespace
}  // namespace raydar

namespace raydar {
namespace {

TEST(ImuDoppler, WithoutAhrsOutputIntegratesTheGyro) {
  DopplerStream s;
  for (ImuSample& m : s.imu) m.has_orientation = false;
  ImuDoppler m;
  const auto est = synth::replay(m, s.calib, s.imu, s.scans);
  ASSERT_EQ(est.size(), s.scans.size());
  // The drive starts level-ish at heading 0, so N ≈ W; trapezoidal gyro integration at 400 Hz
  // keeps the attitude within 1e-5 rad over the 36 s drive.
  for (const OdometryEstimate& e : est)
    ASSERT_LT(so3::angle(e.q_W_B * s.truth.pose(e.t).q_W_B.conjugate()), 1e-5) << e.t;
  const Vec3 p0 = s.truth.pose(est.front().t).p_W;
  const double L = synth::path_length(s.truth, est.front().t, est.back().t);
  EXPECT_LT((est.back().p_W - (s.truth.pose(est.back().t).p_W - p0)).norm(), 1e-4 * L);
}

}  // namespace
}  // namespace raydar
