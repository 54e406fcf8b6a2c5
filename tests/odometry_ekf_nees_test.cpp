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

// The covariance of [δp, δv, δθ] of an estimate whose only uncertainties are its body-frame velocity
// (σ_along, σ_cross, σ_up in its own axes) and its heading (σ_psi): δv = R̂ δv_B − [v̂]× δθ, the
// first-order relation nees_body_velocity inverts; position and roll/pitch get small, independent σ.
Eigen::Matrix<double, 9, 9> body_velocity_and_heading_covariance(const OdometryEstimate& e, const Vec3& sigma_vB,
                                                                 double sigma_psi) {
  Eigen::Matrix<double, 9, 9> P = Eigen::Matrix<double, 9, 9>::Zero();
  P.block<3, 3>(0, 0) = Mat3::Identity() * 0.01;
  const Mat3 R = e.q_W_B.toRotationMatrix();
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();  // [δv; δθ] = A [δv_B; δθ]
  A.block<3, 3>(0, 0) = R;
  A.block<3, 3>(0, 3) = -so3::hat(e.v_W);
  A.block<3, 3>(3, 3) = Mat3::Identity();
  Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Zero();
  S.diagonal() << sigma_vB.cwiseAbs2(), 1e-6, 1e-6, sigma_psi * sigma_psi;
  P.block<6, 6>(3, 3) = A * S * A.transpose();
  return P;
}

OdometryEstimate moving_estimate() {
  OdometryEstimate e;
  e.has_covariance = true;
  e.p_W = Vec3(10, -4, 1);
  e.q_W_B = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.05, Vec3::UnitY()));
  e.v_W = e.q_W_B * Vec3(5.0, 0.1, 0.0);  // 5 m/s forward, as in the mine
  return e;
}

TEST(Nees, BodyVelocityNeesHasItsDegreesOfFreedomUnderItsCovariance) {
  // Errors drawn from the estimate's own P (heading σ 2°: |v|σ_ψ = 0.17 m/s, ten times the body σ,
  // so a wrong sign or a missing [v̂]× term in the Jacobian would show as a NEES far above 3).
  OdometryEstimate e = moving_estimate();
  e.P = body_velocity_and_heading_covariance(e, Vec3(0.02, 0.03, 0.02), 2.0 * kPi / 180.0);
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> L(e.P);
  const Eigen::Matrix<double, 9, 9> Lm = L.matrixL();
  Rng rng(7);
  const int n = 4000;
  double sum_body = 0, sum_world = 0, sum_body9 = 0;
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<double, 9, 1> z;
    for (int k = 0; k < 9; ++k) z(k) = rng.normal();
    const Eigen::Matrix<double, 9, 1> d = Lm * z;
    const Vec3 v = e.v_W + d.segment<3>(3);
    const Quat q = so3::exp(d.segment<3>(6)) * e.q_W_B;
    sum_body += nees_body_velocity(e, v, q);
    sum_body9 += nees_with_body_velocity(e, e.p_W + d.segment<3>(0), v, q);
    const Eigen::Matrix<double, 9, 1> err = nees_error(e, e.p_W + d.segment<3>(0), v, q);
    sum_world += err.segment<3>(3).dot(e.P.block<3, 3>(3, 3).llt().solve(err.segment<3>(3)));
  }
  // χ²(3) mean 3, variance 6: the mean of 4000 has σ 0.039; 5σ bands. At 2° both frames agree.
  EXPECT_NEAR(sum_body / n, 3.0, 0.2);
  EXPECT_NEAR(sum_world / n, 3.0, 0.2);
  EXPECT_NEAR(sum_body9 / n, 9.0, 0.35);  // χ²(9): σ of the mean 0.067
}

TEST(Nees, AHeadingErrorBeyondFirstOrderInflatesTheWorldFrameVelocityNeesOnly) {
  // The mechanism of docs/ODOMETRY_DOPPLER.md §5: a filter sure of its body velocity (σ 2 cm/s
  // along the track) and unsure of its heading (σ 12°) that is 14° off in heading with an exact
  // body velocity. Its world-frame velocity error is the chord Exp(ψ)v̂ − v̂: |v| sin ψ across the
  // track, which P holds (|v|σ_ψ), and |v|(1 − cos ψ) = 0.15 m/s along it, second order in ψ, which
  // no covariance of [δv, δθ] can hold: the world-frame block's NEES is ~60, the heading's 1.4
  // and the body-frame velocity's 0.
  OdometryEstimate e = moving_estimate();
  const double sigma_psi = 12.0 * kPi / 180.0, psi = 14.0 * kPi / 180.0;
  e.P = body_velocity_and_heading_covariance(e, Vec3(0.02, 0.03, 0.02), sigma_psi);
  const Quat q_true = so3::exp(Vec3(0, 0, psi)) * e.q_W_B;
  const Vec3 v_true = q_true * (e.q_W_B.conjugate() * e.v_W);  // the same body velocity
  const Eigen::Matrix<double, 9, 1> err = nees_error(e, e.p_W, v_true, q_true);
  const double world = err.segment<3>(3).dot(e.P.block<3, 3>(3, 3).llt().solve(err.segment<3>(3)));
  const double speed_h = std::hypot(e.v_W.x(), e.v_W.y());
  const double along = speed_h * (1.0 - std::cos(psi));
  EXPECT_GT(world, 0.8 * (along / 0.02) * (along / 0.02));
  EXPECT_NEAR(err(8) * err(8) / e.P(8, 8), (psi / sigma_psi) * (psi / sigma_psi), 0.05);
  EXPECT_LT(nees_body_velocity(e, v_true, q_true), 1e-12);
  EXPECT_NEAR(nees_with_body_velocity(e, e.p_W, v_true, q_true), (psi / sigma_psi) * (psi / sigma_psi), 0.05);
  EXPECT_GT(nees(e, e.p_W, v_true, q_true), world);
  // Same heading error, a first-order-sized velocity error instead: the two frames agree.
  const Vec3 v_lin = e.v_W + Vec3(0, 0, psi).cross(e.v_W);
  const Eigen::Matrix<double, 9, 1> err_lin = nees_error(e, e.p_W, v_lin, q_true);
  EXPECT_LT(err_lin.segment<3>(3).dot(e.P.block<3, 3>(3, 3).llt().solve(err_lin.segment<3>(3))), 2.0);
}

TEST(Nees, BodyVelocityNeesIsNaNWithoutAPositiveDefiniteCovariance) {
  OdometryEstimate e = moving_estimate();
  e.has_covariance = false;
  EXPECT_TRUE(std::isnan(nees_body_velocity(e, e.v_W, e.q_W_B)));
  EXPECT_TRUE(std::isnan(nees_with_body_velocity(e, e.p_W, e.v_W, e.q_W_B)));
  e.has_covariance = true;
  e.P.setZero();
  EXPECT_TRUE(std::isnan(nees_body_velocity(e, e.v_W, e.q_W_B)));
  EXPECT_TRUE(std::isnan(nees_with_body_velocity(e, e.p_W, e.v_W, e.q_W_B)));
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
