// icp and icp_4dof (point-to-plane scan-to-submap with the IMU+Doppler prior) on synthetic tunnel drives.
#include <gtest/gtest.h>

#include "odometry/icp_odometry.hpp"
#include "odometry/imu_doppler.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "tests/support/scan_synthetic.hpp"

namespace raydar {
namespace {

synth::SequenceOptions biased_radar() {
  synth::SequenceOptions o;
  o.doppler_scale = 1.05;  // the prior alone then drifts 5 % of the distance
  return o;
}

TEST(IcpOdometry, PriorAloneDriftsWithTheDopplerScaleError) {
  ImuDoppler dr(ImuDopplerConfig{}, 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(dr, biased_radar());
  EXPECT_GT(r.final_drift_pct, 4.0);
}

TEST(IcpOdometry, SixDofCorrectsTheDriftingPriorInATunnel) {
  IcpOdometry icp(default_icp_config(false), 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(icp, biased_radar());
  EXPECT_GT(r.scans, 70u);
  EXPECT_EQ(r.fresh, r.scans);
  EXPECT_LT(r.final_drift_pct, 1.0);
  EXPECT_LT(r.max_rot_err_deg, 1.0);
  EXPECT_FALSE(icp.diverged());
}

TEST(IcpOdometry, FourDofKeepsRollAndPitchOfTheImuAttitude) {
  IcpOdometry icp(default_icp_config(true), 1);
  ImuDoppler dr(ImuDopplerConfig{}, 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(icp, biased_radar());
  const synth::SequenceResult p = synth::run_tunnel_sequence(dr, biased_radar());
  ASSERT_EQ(r.est.size(), p.est.size());
  EXPECT_LT(r.final_drift_pct, 1.0);
  for (std::size_t k = 0; k < r.est.size(); ++k) {
    // Same roll and pitch as the IMU+Doppler pose (which carries the AHRS attitude): the two
    // attitudes differ by a rotation about world z only.
    const Mat3 D = r.est[k].linear() * p.est[k].linear().transpose();
    EXPECT_NEAR(D(2, 2), 1.0, 1e-12) << k;
    EXPECT_NEAR(D(0, 2), 0.0, 1e-9) << k;
    EXPECT_NEAR(D(1, 2), 0.0, 1e-9) << k;
  }
}

TEST(IcpOdometry, ScansBeforeTheFirstImuSampleDoNotMakeThePriorJump) {
  synth::SequenceOptions o = biased_radar();
  o.imu_start_s = 1.0;  // ten scans without an attitude
  IcpOdometry icp(default_icp_config(false), 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(icp, o);
  EXPECT_EQ(r.fresh, r.scans);
  for (std::size_t k = 1; k < r.est.size(); ++k)
    EXPECT_LT((r.est[k].translation() - r.est[k - 1].translation()).norm(), 0.5) << k;
  EXPECT_LT(r.final_drift_pct, 1.5);
}

TEST(IcpOdometry, LosingTheMapLatchesDivergedAndKeepsEmittingPriorPoses) {
  IcpOdometryConfig cfg = default_icp_config(false);
  cfg.registration.min_inliers = 100000;  // no scan can ever register
  cfg.divergence_streak = 5;
  IcpOdometry icp(cfg, 1);
  const synth::SequenceResult r = synth::run_tunnel_sequence(icp, biased_radar());
  EXPECT_GT(r.scans, 70u);
  EXPECT_EQ(r.fresh, 1u);  // only the first scan (which starts the map)
  EXPECT_TRUE(icp.diverged());
  EXPECT_EQ(icp.failed_registrations(), r.scans - 1);
  EXPECT_GT(r.final_drift_pct, 4.0);  // it is the prior now
}

TEST(ScanMatchingMethods, FactoryMakesEveryIdAndRejectsUnknownOnes) {
  const Config cfg = Config::from_string("odometry: { icp: { trim_ratio: 0.85, preprocess: { voxel_m: 0.5 } } }", "test.yaml");
  for (const std::string& id : scan_matcher_ids()) {
    const auto m = make_scan_matcher(id, cfg.root().section("odometry").section(id), 1);
    ASSERT_TRUE(m);
    EXPECT_EQ(m->id(), id);
    EXPECT_NE(dynamic_cast<ScanMatcher*>(m.get()), nullptr);
  }
  EXPECT_THROW(make_scan_matcher("gicp", cfg.root(), 1), UsageError);
  const Config bad = Config::from_string("icp: { trim_ratio: 1.5 }", "bad.yaml");
  EXPECT_THROW(make_scan_matcher("icp", bad.root().section("icp"), 1), UsageError);
}

}  // namespace
}  // namespace raydar
