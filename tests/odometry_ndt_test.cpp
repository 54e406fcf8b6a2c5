// ndt (scan-to-keyframe NDT with the IMU+Doppler prior) on synthetic tunnel drives.
#include <gtest/gtest.h>

#include "odometry/keyframe_odometry.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "tests/support/scan_synthetic.hpp"

namespace raydar {
namespace {

TEST(NdtOdometry, CorrectsTheDriftingPriorInAHall) {
  synth::SequenceOptions o;
  o.hall = true;  // 1 m voxels need structure along the drive; a smooth tunnel leaves x unobserved
  o.doppler_scale = 1.05;  // the prior alone drifts 5 % (odometry_icp_test)
  KeyframeOdometry m("ndt", default_keyframe_config("ndt"), 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(m, o);
  EXPECT_GT(r.scans, 70u);
  EXPECT_LT(r.final_drift_pct, 2.0);
  EXPECT_LT(r.max_rot_err_deg, 1.5);
  EXPECT_FALSE(m.diverged());
}

TEST(NdtOdometry, DefaultsFollowNdtOmp) {
  const KeyframeOdometryConfig c = default_keyframe_config("ndt");
  EXPECT_TRUE(c.use_prior);
  EXPECT_DOUBLE_EQ(c.ndt.resolution_m, 1.0);
  EXPECT_EQ(c.ndt.min_points_per_voxel, 6);
  EXPECT_DOUBLE_EQ(c.ndt_outlier_ratio, 0.55);
  EXPECT_DOUBLE_EQ(c.registration.max_step, 0.1);
  EXPECT_EQ(c.registration.max_iterations, 64);
}

}  // namespace
}  // namespace raydar
