// ScanProducts (odometry/scan_products.hpp): a key is made once per scan however many ask, at once
// or one after another; another key, type or scan object is not served from it; and the built-in
// methods that share them give, bit for bit, the estimates they give each on its own.
#include "odometry/scan_products.hpp"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "odometry/imu_doppler.hpp"
#include "odometry/methods.hpp"
#include "support/scan_synthetic.hpp"
#include "sim/config.hpp"

namespace raydar {
namespace {

TEST(ScanProducts, AnEqualKeyIsMadeOnceAndAnotherKeyOrTypeIsMadeAgain) {
  const RadarScan scan;
  ScanProducts products(scan);
  int made = 0;
  const auto a = products.get<int>(std::string("a"), [&] { return ++made; });
  const auto a_again = products.get<int>(std::string("a"), [&] { return ++made; });
  const auto b = products.get<int>(std::string("b"), [&] { return ++made; });
  const auto a_double = products.get<double>(std::string("a"), [&] { return 10.0 * ++made; });
  EXPECT_EQ(a.get(), a_again.get());
  EXPECT_EQ(*a, 1);
  EXPECT_EQ(*b, 2);
  EXPECT_EQ(*a_double, 30.0);
  EXPECT_EQ(made, 3);
  EXPECT_EQ(products.size(), 3u);
}

TEST(ScanProducts, AnotherScanObjectWithTheSameContentIsNotServed) {
  RadarScan scan;
  scan.points.resize(3);
  const RadarScan copy = scan;
  ScanProducts products(scan);
  int made = 0;
  const auto mine = shared_product<int>(&products, scan, 1, [&] { return ++made; });
  const auto other = shared_product<int>(&products, copy, 1, [&] { return ++made; });
  const auto none = shared_product<int>(nullptr, scan, 1, [&] { return ++made; });
  EXPECT_EQ(*mine, 1);
  EXPECT_EQ(*other, 2);
  EXPECT_EQ(*none, 3);
  EXPECT_EQ(products.size(), 1u);
}

TEST(ScanProducts, ManyTasksAskingAtOnceGetOneValueMadeOnceWithItsOwnParallelLoop) {
  const RadarScan scan;
  ScanProducts products(scan);
  std::atomic<int> made{0};
  std::vector<const std::vector<int>*> got(64, nullptr);
  std::vector<std::shared_ptr<const std::vector<int>>> keep(64);
  tbb::parallel_for(std::size_t(0), got.size(), [&](std::size_t i) {
    // Each asker also asks a second key from inside the first one's making: nesting must not
    // deadlock, and the inner key too is made once.
    keep[i] = products.get<std::vector<int>>(0, [&] {
      ++made;
      std::vector<int> v(10000);
      tbb::parallel_for(std::size_t(0), v.size(), [&](std::size_t j) {
        v[j] = static_cast<int>(j) + *products.get<int>(1, [&] { ++made; return 7; });
      });
      return v;
    });
    got[i] = keep[i].get();
  });
  EXPECT_EQ(made.load(), 2);
  for (const auto* p : got) EXPECT_EQ(p, got[0]);
  EXPECT_EQ((*got[0])[9999], 9999 + 7);
}

// The imu_doppler method and the five scan matchers (or the methods `ids`) down the synthetic
// tunnel, fed one after the other per scan; with `share`, through one ScanProducts per scan as the suite does. `odometry`:
// the methods' keys, as a scenario's odometry section.
const std::vector<std::string> kSix = {"imu_doppler", "icp", "icp_4dof", "apdgicp", "apdgicp_imu_prior", "ndt"};

std::vector<std::vector<OdometryEstimate>> run_together(bool share, const std::string& odometry, std::size_t* products_per_scan,
                                                        const std::vector<std::string>& ids = kSix) {
  const Config cfg = Config::from_string(odometry, "<test>");
  std::vector<std::unique_ptr<OdometryMethod>> methods;
  for (const std::string& id : ids) methods.push_back(make_method(id, cfg.root().section(id), 1));
  const synth::SequenceOptions o;
  const Trajectory traj = synth::tunnel_drive(o.duration_s + 0.5, o.speed_mps);
  const synth::Scene scene = synth::Scene::tunnel(o.speed_mps * o.duration_s + 45.0);
  Calibration calib;
  calib.T_B_radar = o.T_B_R;
  for (auto& m : methods) m->set_calibration(calib);
  Rng rng = Rng::stream(o.seed, "synth.sequence");
  std::vector<std::vector<OdometryEstimate>> est(methods.size());
  double t_imu = 0.0;
  std::uint32_t seq = 0;
  *products_per_scan = 0;
  for (double t = 0.1; t <= 4.0; t += 1.0 / o.radar_rate_hz, ++seq) {
    for (; t_imu <= t; t_imu += 1.0 / o.imu_rate_hz)
      for (auto& m : methods) m->add_imu(synth::ideal_imu(traj, t_imu));
    const TrajectoryState s = traj.state(t);
    const RadarScan scan = synth::radar_scan(scene, s.T_W_B() * o.T_B_R, synth::radar_velocity_R(s, o.T_B_R), t, seq, o.sensor, rng);
    ScanProducts products(scan);
    for (std::size_t i = 0; i < methods.size(); ++i) {
      if (share) methods[i]->share_products(&products);
      if (auto e = methods[i]->add_radar(scan)) est[i].push_back(*e);
      methods[i]->share_products(nullptr);
    }
    *products_per_scan = std::max(*products_per_scan, products.size());
  }
  return est;
}

void expect_same_estimates(const std::vector<std::vector<OdometryEstimate>>& alone,
                           const std::vector<std::vector<OdometryEstimate>>& shared) {
  ASSERT_EQ(alone.size(), shared.size());
  for (std::size_t i = 0; i < alone.size(); ++i) {
    ASSERT_EQ(alone[i].size(), shared[i].size()) << i;
    ASSERT_GT(alone[i].size(), 30u) << i;
    for (std::size_t k = 0; k < alone[i].size(); ++k) {
      EXPECT_EQ(alone[i][k].p_W, shared[i][k].p_W) << i << " scan " << k;
      EXPECT_EQ(alone[i][k].q_W_B.coeffs(), shared[i][k].q_W_B.coeffs()) << i << " scan " << k;
      EXPECT_EQ(alone[i][k].fresh, shared[i][k].fresh) << i << " scan " << k;
    }
  }
}

TEST(ScanProducts, TheMethodsSharingThemEstimateBitForBitWhatEachEstimatesAlone) {
  std::size_t alone_products = 0, shared_products = 0;
  const auto alone = run_together(false, "{}", &alone_products);
  const auto shared = run_together(true, "{}", &shared_products);
  // Per scan: one ego-velocity fit for the six dead reckonings, the icp variants' preprocessing,
  // the keyframe methods' preprocessing and the two APDGICPs' cloud.
  EXPECT_EQ(alone_products, 0u);
  EXPECT_EQ(shared_products, 4u);
  expect_same_estimates(alone, shared);
}

TEST(ScanProducts, AMethodConfiguredApartMakesItsOwn) {
  // icp_4dof's prior with another RANSAC band, apdgicp_imu_prior with 15 neighbours per covariance:
  // each is a key of its own, and every estimate is still each method's alone.
  const std::string odometry =
      "{icp_4dof: {prior: {ego_velocity: {inlier_threshold_mps: 0.12}}}, apdgicp_imu_prior: {covariance_knn: 15}}";
  std::size_t alone_products = 0, shared_products = 0;
  const auto alone = run_together(false, odometry, &alone_products);
  const auto shared = run_together(true, odometry, &shared_products);
  EXPECT_EQ(shared_products, 6u);
  expect_same_estimates(alone, shared);
  const auto defaults = run_together(false, "{}", &alone_products, {"apdgicp_imu_prior"});
  ASSERT_EQ(defaults[0].size(), alone[4].size());
  EXPECT_NE(defaults[0].back().p_W, alone[4].back().p_W);  // the keys do change that method
}

}  // namespace
}  // namespace raydar
