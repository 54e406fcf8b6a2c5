// icp and icp_4dof (point-to-plane scan-to-submap with the IMU+Doppler prior) on synthetic tunnel drives.
#include <gtest/gtest.h>

#include "odometry/icp_odometry.hpp"
#include "odometry/imu_doppler.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "tests/support/scan_synthetic.hpp"

namespace raydar {
namespace {

using synth::biased_radar;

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

// `guess`: without the IMU+Doppler increment the registrations start from the last registered
// motion or from none. The synthetic sensor casts the same fan of rays every scan, so consecutive
// scans repeat in the sensor frame and a registration started from no motion is pulled to no
// motion: the scans alone under-measure the drive (tens of percent), where the same ICP started
// from the 5 %-biased IMU+Doppler guess ends under 1 % (SixDofCorrectsTheDriftingPriorInATunnel).
// When no scan can register the method stays where it is in both modes (a failed registration
// measured no motion), instead of following the prior, which drifts 5 %.
TEST(IcpOdometry, GuessWithoutThePriorLeavesTheScansAloneAndTheyUnderMeasureTheMotion) {
  for (const auto guess : {IcpOdometryConfig::Guess::ConstantVelocity, IcpOdometryConfig::Guess::None}) {
    IcpOdometryConfig cfg = default_icp_config(false);
    cfg.guess = guess;
    IcpOdometry icp(cfg, 1);
    const synth::SequenceResult r = synth::run_tunnel_sequence(icp, biased_radar());
    ASSERT_GT(r.est.size(), 70u);
    EXPECT_GT(r.final_drift_pct, 10.0) << int(guess);
    const double travelled = (r.est.back().translation() - r.est.front().translation()).norm();
    const double truth = (r.truth.back().translation() - r.truth.front().translation()).norm();
    EXPECT_LT(travelled, 0.9 * truth) << int(guess);  // short of the truth, not past it
    for (const Iso3& T : r.est) ASSERT_TRUE(T.matrix().allFinite()) << int(guess);
    cfg.registration.min_inliers = 100000;  // no scan can ever register
    IcpOdometry lost(cfg, 1);
    const synth::SequenceResult l = synth::run_tunnel_sequence(lost, biased_radar());
    ASSERT_GT(l.est.size(), 2u);
    for (std::size_t k = 1; k < l.est.size(); ++k)
      EXPECT_TRUE(l.est[k].isApprox(l.est[0], 1e-12)) << int(guess) << " scan " << k;
  }
}

TEST(ScanMatchingMethods, IcpGuessKeyTakesThreeModesAndNamesThemOnABadValue) {
  const Config cfg = Config::from_string("icp: { guess: constant_velocity }\nicp_4dof: { guess: none }\n", "g.yaml");
  EXPECT_EQ(parse_icp_config(cfg.root().section("icp"), false).guess, IcpOdometryConfig::Guess::ConstantVelocity);
  EXPECT_EQ(parse_icp_config(cfg.root().section("icp_4dof"), true).guess, IcpOdometryConfig::Guess::None);
  EXPECT_EQ(parse_icp_config(Config::from_string("icp: {}", "g.yaml").root().section("icp"), false).guess,
            IcpOdometryConfig::Guess::ImuDoppler);
  try {
    parse_icp_config(Config::from_string("icp:\n  guess: kiss\n", "bad.yaml").root().section("icp"), false);
    ADD_FAILURE() << "no error";
  } catch (const UsageError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.yaml:2"), std::string::npos) << w;
    EXPECT_NE(w.find("guess"), std::string::npos) << w;
    EXPECT_NE(w.find("constant_velocity"), std::string::npos) << w;
  }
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
