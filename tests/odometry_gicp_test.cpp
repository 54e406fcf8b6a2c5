// apdgicp and apdgicp_imu_prior (scan-to-keyframe APDGICP, the 4DRadarSLAM front-end) on
// synthetic tunnel drives.
#include <gtest/gtest.h>

#include "odometry/keyframe_odometry.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "odometry_scan_synthetic.hpp"

namespace raydar {
namespace {

synth::SequenceOptions biased_radar() {
  synth::SequenceOptions o;
  o.doppler_scale = 1.05;  // the IMU+Doppler prior alone drifts 5 % (odometry_icp_test)
  return o;
}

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

}  // namespace
}  // namespace raydar
