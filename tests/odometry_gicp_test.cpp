// apdgicp and apdgicp_imu_prior (scan-to-keyframe APDGICP, the 4DRadarSLAM front-end) on
// synthetic tunnel drives.
#include <gtest/gtest.h>

#include "odometry/factors.hpp"
#include "odometry/keyframe_odometry.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "tests/support/scan_synthetic.hpp"

namespace raydar {
namespace {

using synth::biased_radar;

// The 4DRadarSLAM setting: an Eagle-like radar (120° × 30°) and its published radar covariance
// parameters (dist_var 0.86, azimuth 0.5°, elevation 1.0°), in a structured hall.
synth::SequenceOptions eagle_hall() {
  synth::SequenceOptions o;
  o.hall = true;
  o.sensor.fov_az_deg = 120.0;
  o.sensor.rays = 4000;
  return o;
}
KeyframeOdometryConfig eagle_config(const std::string& id) {
  KeyframeOdometryConfig c = default_keyframe_config(id);
  c.radar = RadarCovarianceModel{0.86, 0.5, 1.0, RadarCovarianceModel::Axes::Intended};
  return c;
}

TEST(ApdgicpOdometry, WithoutPriorTracksAnEagleLikeDriveThroughAHall) {
  KeyframeOdometry m("apdgicp", eagle_config("apdgicp"), 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(m, eagle_hall());
  EXPECT_GT(r.scans, 70u);
  EXPECT_EQ(r.fresh, r.scans);
  EXPECT_LT(r.final_drift_pct, 2.0);
  EXPECT_LT(r.max_rot_err_deg, 1.5);
  EXPECT_FALSE(m.diverged());
  EXPECT_GT(m.keyframes(), 20u);  // ~20 m at 0.5 m per keyframe, but not one per scan
  EXPECT_LT(m.keyframes(), r.scans);
}

TEST(ApdgicpOdometry, ImuPriorVariantOnEagleLikeScansDriftsLess) {
  KeyframeOdometry m("apdgicp_imu_prior", eagle_config("apdgicp_imu_prior"), 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(m, eagle_hall());
  EXPECT_LT(r.final_drift_pct, 1.0);
  EXPECT_FALSE(m.diverged());
}

TEST(ApdgicpOdometry, AsCodedRadarCovarianceAxesDriftMoreThanIntended) {
  KeyframeOdometryConfig cfg = eagle_config("apdgicp");
  cfg.radar.axes = RadarCovarianceModel::Axes::AsCoded;
  KeyframeOdometry as_coded("apdgicp", cfg, 1);
  KeyframeOdometry intended("apdgicp", eagle_config("apdgicp"), 1);
  const synth::SequenceResult a = synth::run_tunnel_sequence(as_coded, eagle_hall());
  const synth::SequenceResult b = synth::run_tunnel_sequence(intended, eagle_hall());
  EXPECT_EQ(a.fresh, a.scans);  // it still tracks …
  EXPECT_GT(a.final_drift_pct, 2.0 * b.final_drift_pct);  // … but the swapped axes cost accuracy
}

// The Hugin defaults (odometry/keyframe_odometry.hpp) in the tunnel, with a prior drifting 5 %.
TEST(ApdgicpOdometry, ImuPriorVariantCorrectsTheDriftingPriorInATunnel) {
  KeyframeOdometry m("apdgicp_imu_prior", default_keyframe_config("apdgicp_imu_prior"), 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(m, biased_radar());
  EXPECT_LT(r.final_drift_pct, 2.0);
  EXPECT_LT(r.max_rot_err_deg, 1.5);
  EXPECT_FALSE(m.diverged());
}

TEST(ApdgicpOdometry, RejectedJumpsKeepTheGuessAndLatchDiverged) {
  KeyframeOdometryConfig cfg = default_keyframe_config("apdgicp_imu_prior");
  cfg.max_acceptable_trans_m = 1e-4;  // every real motion is now an unacceptable jump
  cfg.divergence_streak = 3;
  KeyframeOdometry m("apdgicp_imu_prior", cfg, 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(m, biased_radar());
  EXPECT_EQ(r.fresh, 1u);
  EXPECT_TRUE(m.diverged());
  EXPECT_GT(r.final_drift_pct, 4.0);  // the poses are the (biased) prior's
}

// A turn in the hall at 0.8 m/s on a 2.5 m radius (18°/s, 1.8° per scan at 10 Hz) with two empty
// scans: those two registrations fail. Without a prior the guess stays at the last accepted
// motion, so the next scan's correct result lies three intervals (5.5°) from it. A fixed 3° bound
// would reject it and every later one (the turn only widens the gap) and the method would be lost.
TEST(ApdgicpOdometry, WithoutPriorRecoversFromFailedScansInATurn) {
  const synth::Scene scene = synth::hall(40.0);
  const double speed = 0.8, radius = 2.5, rate = speed / radius;
  PoseTrajectory samples;
  for (double t = 0.0; t <= 6.5; t += 0.05) {
    StampedPose p;
    p.t = t;
    p.p_W = Vec3(10.0 + radius * std::sin(rate * t), radius * (1.0 - std::cos(rate * t)), 0.0);
    p.q_W_B = Quat(Eigen::AngleAxisd(rate * t, Vec3::UnitZ()));
    samples.push_back(p);
  }
  const Trajectory traj = Trajectory::fit(samples);
  Calibration calib;
  calib.T_B_radar = make_iso(Quat::Identity(), Vec3(0.3, 0.0, 0.6));
  KeyframeOdometry m("apdgicp", eagle_config("apdgicp"), 1);
  m.set_calibration(calib);
  synth::SensorModel sensor;
  sensor.fov_az_deg = 120.0;
  sensor.rays = 4000;
  Rng rng = Rng::stream(3, "turn");
  double t_imu = 0.0;
  std::uint32_t seq = 0;
  std::size_t stale_after_gap = 0;
  Iso3 first_est = Iso3::Identity(), first_true = Iso3::Identity(), last_est = Iso3::Identity(), last_true = Iso3::Identity();
  for (double t = 0.1; t <= 6.0; t += 0.1, ++seq) {
    for (; t_imu <= t; t_imu += 0.005) m.add_imu(synth::ideal_imu(traj, t_imu));
    const TrajectoryState s = traj.state(t);
    RadarScan scan = synth::radar_scan(scene, s.T_W_B() * calib.T_B_radar, synth::radar_velocity_R(s, calib.T_B_radar), t, seq, sensor, rng);
    if (seq == 20 || seq == 21) scan.points.clear();
    const auto e = m.add_radar(scan);
    ASSERT_TRUE(e);
    if (seq == 20 || seq == 21) {
      EXPECT_FALSE(e->fresh);
    }
    if (seq > 21 && !e->fresh) ++stale_after_gap;
    last_est = make_iso(e->q_W_B, e->p_W);
    last_true = s.T_W_B();
    if (seq == 0) first_est = last_est, first_true = last_true;
  }
  EXPECT_EQ(stale_after_gap, 0u);
  EXPECT_FALSE(m.diverged());
  // The missed motion (0.16 m, 3.7°) is not lost: the next scan is matched to the keyframe, not to
  // the stale guess. What remains at the end of the 4.7 m, 135° turn is registration error.
  const Iso3 E = (first_true * first_est.inverse() * last_est).inverse() * last_true;
  EXPECT_LT(E.translation().norm(), 0.15);
  EXPECT_LT(so3::angle(Quat(E.linear())) * 180.0 / M_PI, 2.0);
}

// Two exact scans of the hall on the radar simulator's fixed angular grid (Hugin cells of
// 1.25° × 1.7° with 4 × 4 sub-rays), one keyframe step apart (0.5 m, 1.7°), at nine spots. Each
// pair is registered from the true relative pose with convergence tightened to 1e-7, so the result
// is the cost's own minimum: with exact data any offset from the truth is a bias of the cost.
struct PairBias {
  double rot_rad = 0.0, trans_m = 0.0;  // mean over the pairs of ‖log R_err‖, ‖t_err‖
};
PairBias mean_grid_pair_bias(RadarCovarianceModel::Fusion fusion) {
  KeyframeOdometryConfig cfg = default_keyframe_config("apdgicp");  // Hugin radar covariance
  cfg.radar.fusion = fusion;
  RegistrationConfig reg = cfg.registration;
  reg.max_iterations = 200;
  reg.rotation_eps_rad = 1e-7;
  reg.translation_eps_m = 1e-7;
  const synth::Scene scene = synth::hall(40.0);
  const synth::SensorModel sensor;  // 80° × 30°, 42 m
  const Iso3 T_kf_cur = make_iso(Quat(Eigen::AngleAxisd(0.03, Vec3::UnitZ())), Vec3(0.5, 0.05, 0.0));
  PairBias bias;
  int pairs = 0;
  for (const double y0 : {-3.0, 0.0, 3.0})
    for (const double x0 : {-5.0, 0.0, 5.0}) {
      const Iso3 T_W_kf = make_iso(Quat::Identity(), Vec3(x0, y0, 0.2));
      KdTree kf_tree, cur_tree;
      const PointCloud kf = apdgicp_cloud(synth::grid_scan_points(scene, T_W_kf, sensor, 0.3125, 0.425), cfg, &kf_tree);
      const PointCloud cur = apdgicp_cloud(synth::grid_scan_points(scene, T_W_kf * T_kf_cur, sensor, 0.3125, 0.425), cfg, &cur_tree);
      GicpFactor factor(kf, kf_tree, cur, cfg.registration.max_correspondence_distance_m);
      const RegistrationResult r = register_scan(factor, T_kf_cur, reg);
      const Iso3 E = T_kf_cur.inverse() * r.T;
      bias.rot_rad += so3::angle(Quat(E.linear()));
      bias.trans_m += E.translation().norm();
      ++pairs;
    }
  bias.rot_rad /= pairs;
  bias.trans_m /= pairs;
  return bias;
}

// The fix for the ideal-car-park roll/pitch drift (docs/ODOMETRY_SCAN_MATCHING.md): adding the
// radar covariance (physical m², up to ~1 m² across the beam at 34 m) to the unit-scale PLANE disc
// spoils the disc's 1000 : 1 shape, and the systematic in-plane offsets between two sampling grids
// then bias the fit. Scaling the disc by its normal variance keeps the shape and the bias drops.
TEST(ApdgicpRadarCovariance, NormalScaledFusionRemovesTheBiasThatAddingItToThePlaneDiscCauses) {
  const PairBias additive = mean_grid_pair_bias(RadarCovarianceModel::Fusion::Additive);
  const PairBias scaled = mean_grid_pair_bias(RadarCovarianceModel::Fusion::NormalScaled);
  EXPECT_GT(additive.trans_m, 0.015);  // measured 2.3 cm, 0.81 mrad
  EXPECT_GT(additive.rot_rad, 6e-4);
  EXPECT_LT(scaled.trans_m, 0.01);     // measured 0.7 cm, 0.35 mrad
  EXPECT_LT(scaled.rot_rad, 4.5e-4);
  EXPECT_LT(scaled.rot_rad, 0.6 * additive.rot_rad);
}

}  // namespace
}  // namespace raydar
