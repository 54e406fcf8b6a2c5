// evo-compatible metrics on hand-computed cases and a generated fixture with independently derived
// expected values.
#include <gtest/gtest.h>

#include <cmath>

#include "odometry/metrics.hpp"
#include "sim/error.hpp"

using namespace raydar;
using namespace raydar::metrics;

namespace {

// A square-ish loop (so alignment is well posed), 1 pose per 0.1 s, heading along the path.
PoseTrajectory loop(int n = 400) {
  PoseTrajectory out;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    StampedPose p;
    p.t = 0.1 * i;
    p.p_W = Vec3(20 * std::cos(a), 10 * std::sin(a), 0.5 * std::sin(3 * a));
    p.q_W_B = Quat(Eigen::AngleAxisd(a + M_PI / 2, Vec3::UnitZ()));
    out.push_back(p);
  }
  return out;
}

PoseTrajectory transformed(const PoseTrajectory& in, const Quat& q, const Vec3& t, double scale = 1.0) {
  PoseTrajectory out = in;
  for (auto& p : out) {
    p.p_W = q * (scale * p.p_W) + t;
    p.q_W_B = q * p.q_W_B;
  }
  return out;
}

}  // namespace

TEST(Metrics, StatsArePopulationStatistics) {
  const Stats s = compute_stats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4));
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));  // ddof = 0
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 4);
}

TEST(Metrics, IdentityHasZeroError) {
  const auto ref = loop();
  const EvalResult r = evaluate(ref, ref, {});
  EXPECT_EQ(r.matched_poses, ref.size());
  EXPECT_NEAR(r.ape.trans_m.max, 0, 1e-12);
  EXPECT_NEAR(r.ape.rot_deg.max, 0, 1e-6);
  EXPECT_NEAR(r.rpe.trans_m.max, 0, 1e-12);
  EXPECT_NEAR(r.final_drift_pct, 0, 1e-12);
}

TEST(Metrics, PureOffsetGivesConstantApeAndIsRemovedByOriginAlignment) {
  const auto ref = loop();
  const auto est = transformed(ref, Quat::Identity(), Vec3(1, 0, 0));
  EvalOptions opt;
  EvalResult r = evaluate(ref, est, opt);
  EXPECT_NEAR(r.ape.trans_m.mean, 1.0, 1e-12);
  EXPECT_NEAR(r.ape.trans_m.std, 0.0, 1e-12);
  EXPECT_NEAR(r.rpe.trans_m.max, 0.0, 1e-12);  // RPE is invariant to a global offset
  EXPECT_NEAR(r.final_drift_pct, 0.0, 1e-9);   // origin-aligned
  opt.align = Align::Origin;
  r = evaluate(ref, est, opt);
  EXPECT_NEAR(r.ape.trans_m.max, 0.0, 1e-12);
}

TEST(Metrics, KnownRotationGivesItsAngleAndSe3AlignmentRemovesIt) {
  const auto ref = loop();
  const double yaw = 0.2;  // rad about z through the world origin
  const auto est = transformed(ref, Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())), Vec3::Zero());
  EvalOptions opt;
  EvalResult r = evaluate(ref, est, opt);
  EXPECT_NEAR(r.ape.rot_deg.mean, yaw * 180 / M_PI, 1e-9);
  // translation error of a point at radius ρ rotated by yaw: 2ρ sin(yaw/2); the first pose is at
  // (20, 0, 0) → 40 sin(0.1).
  EXPECT_NEAR(r.ape.trans_m_per_pose.front(), 40 * std::sin(0.1), 1e-9);
  opt.align = Align::SE3;
  r = evaluate(ref, est, opt);
  EXPECT_NEAR(r.ape.trans_m.max, 0, 1e-9);
  EXPECT_NEAR(r.ape.rot_deg.max, 0, 1e-6);
}

TEST(Metrics, KnownScaleIsRecoveredBySim3ButNotSe3) {
  const auto ref = loop();
  const Quat q(Eigen::AngleAxisd(0.5, Vec3(1, 1, 1).normalized()));
  const auto est = transformed(ref, q, Vec3(3, -2, 1), 0.5);
  std::vector<Vec3> x, y;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    x.push_back(est[i].p_W);
    y.push_back(ref[i].p_W);
  }
  const Similarity s = umeyama(x, y, true);
  EXPECT_NEAR(s.scale, 2.0, 1e-9);
  EXPECT_NEAR(Quat(s.R).angularDistance(q.conjugate()), 0, 1e-9);
  EvalOptions opt;
  opt.align = Align::Sim3;
  EXPECT_NEAR(evaluate(ref, est, opt).ape.trans_m.max, 0, 1e-9);
  opt.align = Align::SE3;
  EXPECT_GT(evaluate(ref, est, opt).ape.trans_m.max, 1.0);
}

TEST(Metrics, StraightLineAlignmentIsDegenerate) {
  PoseTrajectory line;
  for (int i = 0; i < 10; ++i) {
    StampedPose p;
    p.t = i;
    p.p_W = Vec3(i, 0, 0);
    line.push_back(p);
  }
  EvalOptions opt;
  opt.align = Align::SE3;
  EXPECT_THROW(evaluate(line, line, opt), DataError);
}

TEST(Metrics, DroppedPoseIsNotMatched) {
  const auto ref = loop(100);
  auto est = ref;
  est.erase(est.begin() + 37);
  const EvalResult r = evaluate(ref, est, {});
  EXPECT_EQ(r.matched_poses, 99u);
  EXPECT_NEAR(r.ape.trans_m.max, 0, 1e-12);
}

TEST(Metrics, JitteredStampsAssociateWithinMaxDiffOnly) {
  const auto ref = loop(100);
  auto est = ref;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].t += (i % 2 ? 0.004 : -0.004);
  EXPECT_EQ(evaluate(ref, est, {}).matched_poses, 100u);
  for (auto& p : est) p.t += 0.02;  // now 16–24 ms off
  EXPECT_THROW(evaluate(ref, est, {}), DataError);
  EvalOptions opt;
  opt.t_offset_s = -0.02;  // the offset undoes it
  EXPECT_EQ(evaluate(ref, est, opt).matched_poses, 100u);
}

TEST(Metrics, AssociationTakesStampsFromTheShorterTrajectory) {
  // Reference at 100 Hz, estimate at 10 Hz: every estimate pose finds its reference pose.
  PoseTrajectory ref, est;
  for (int i = 0; i < 1000; ++i) {
    StampedPose p;
    p.t = 0.01 * i;
    p.p_W = Vec3(p.t, 0, 0);
    ref.push_back(p);
    if (i % 10 == 3) {
      p.t += 0.001;
      est.push_back(p);
    }
  }
  const Associated a = associate(ref, est, 0.01, 0.0);
  ASSERT_EQ(a.ref.size(), 100u);
  EXPECT_DOUBLE_EQ(a.ref[0].t, 0.03);
  EXPECT_DOUBLE_EQ(a.est[0].t, 0.031);
}

TEST(Metrics, ConsecutiveMetrePairsStartWhereDeltaIsFirstReachedAndDiscardOvershoot) {
  PoseTrajectory p;
  for (int i = 0; i < 14; ++i) {
    StampedPose s;
    s.t = i;
    s.p_W = Vec3(0.3 * i, 0, 0);
    p.push_back(s);
  }
  // running path 0.3, 0.6, 0.9, 1.2 → index 4 recorded, reset; then indices 8, 12.
  const auto pairs = rpe_pairs(p, 1.0, DeltaUnit::Meters, false, 0.1);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t(4), std::size_t(8)));
  EXPECT_EQ(pairs[1], std::make_pair(std::size_t(8), std::size_t(12)));
}

TEST(Metrics, FramePairsConsecutiveAndAll) {
  const auto p = loop(10);
  const auto c = rpe_pairs(p, 3, DeltaUnit::Frames, false, 0.1);
  ASSERT_EQ(c.size(), 3u);  // (0,3) (3,6) (6,9)
  EXPECT_EQ(c[2], std::make_pair(std::size_t(6), std::size_t(9)));
  EXPECT_EQ(rpe_pairs(p, 3, DeltaUnit::Frames, true, 0.1).size(), 7u);  // (i, i+3), i = 0…6
}

TEST(Metrics, AllMetrePairsRespectTolerance) {
  PoseTrajectory p;
  for (int i = 0; i < 20; ++i) {
    StampedPose s;
    s.t = i;
    s.p_W = Vec3(0.45 * i, 0, 0);
    p.push_back(s);
  }
  // nearest j to 1 m is 2 steps (0.9 m): |0.9 − 1| = 0.1 ≤ 0.1 → kept; with tol 0.05 → none.
  const auto pairs = rpe_pairs(p, 1.0, DeltaUnit::Meters, true, 0.1 + 1e-12);
  ASSERT_EQ(pairs.size(), 18u);
  EXPECT_EQ(pairs[0], std::make_pair(std::size_t(0), std::size_t(2)));
  EXPECT_TRUE(rpe_pairs(p, 1.0, DeltaUnit::Meters, true, 0.05).empty());
}

TEST(Metrics, GeneratedScaleDriftFixtureMatchesDerivedValues) {
  // Reference: straight line, 1 m per pose, 1001 poses. Estimate: every step 1 % too long.
  // Independently derived: RPE (1 frame) translation 0.01 m = 1 % per pair; final drift 1 %;
  // KITTI segment L ends at the first pose with dist > L, i.e. L + 1 poses later, so its error is
  // 0.01 (L + 1) m and its contribution 100 · 0.01 (L + 1) / L %.
  const int n = 1001;
  PoseTrajectory ref, est;
  for (int i = 0; i < n; ++i) {
    StampedPose r;
    r.t = 0.1 * i;
    r.p_W = Vec3(i, 0, 0);
    ref.push_back(r);
    r.p_W = Vec3(1.01 * i, 0, 0);
    est.push_back(r);
  }
  EvalOptions opt;
  const EvalResult res = evaluate(ref, est, opt);
  EXPECT_NEAR(res.rpe.trans_m.mean, 0.01, 1e-9);
  EXPECT_NEAR(res.rpe.trans_pct.mean, 1.0, 1e-7);
  EXPECT_NEAR(res.final_drift_pct, 1.0, 1e-9);
  EXPECT_NEAR(res.path_length_m, 1000.0, 1e-9);
  double sum = 0;
  int count = 0;
  for (int f = 0; f < n; f += 10)
    for (int L = 100; L <= 800; L += 100)
      if (f + L + 1 <= n - 1) {
        sum += (L + 1.0) / L;
        ++count;
      }
  ASSERT_TRUE(res.kitti.has_value());
  EXPECT_EQ(res.kitti->segments, std::size_t(count));
  EXPECT_NEAR(res.kitti->trans_pct, sum / count, 1e-7);
  EXPECT_NEAR(res.kitti->rot_deg_per_m, 0.0, 1e-9);
}

TEST(Metrics, GeneratedYawRateFixtureGivesLinearlyGrowingHeadingError) {
  // Estimate heading drifts at 0.01 rad per pose about each pose's own origin (positions exact):
  // APE rotation at pose i is 0.01·i rad; RPE rotation per 1-frame pair is 0.01 rad.
  PoseTrajectory ref = loop(200), est = ref;
  for (std::size_t i = 0; i < est.size(); ++i) est[i].q_W_B = ref[i].q_W_B * Quat(Eigen::AngleAxisd(0.01 * i, Vec3::UnitZ()));
  const EvalResult r = evaluate(ref, est, {});
  EXPECT_NEAR(r.ape.rot_deg.max, 0.01 * 199 * 180 / M_PI, 1e-6);
  EXPECT_NEAR(r.rpe.rot_deg.mean, 0.01 * 180 / M_PI, 1e-6);
  EXPECT_NEAR(r.rpe.rot_deg.std, 0.0, 1e-6);
}

TEST(Metrics, KittiIsNullUnder100Metres) {
  const auto ref = loop(100);  // ~97 m loop
  EXPECT_FALSE(kitti(ref, ref).has_value());
}

TEST(Metrics, NoTimeOverlapIsAClearError) {
  const auto ref = loop(10);
  auto est = ref;
  for (auto& p : est) p.t += 100;
  try {
    evaluate(ref, est, {});
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no matching stamps"), std::string::npos);
  }
}
