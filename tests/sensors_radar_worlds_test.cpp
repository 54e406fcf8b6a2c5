// Point budgets emerge from the model (issue 5, step 7): the Hugin A3 in the mine gives the study's
// ~10 000 points per scan, the Oculii Eagle in the car park its ~5 000. Short world variants keep
// the test fast.
#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>

#include "tests/support/radar_worlds.hpp"
#include "sensors/radar.hpp"
#include "sensors/radar_config.hpp"
#include "sim/rng.hpp"
#include "worlds/carpark.hpp"
#include "worlds/mine.hpp"

using namespace raydar;
using namespace raydar::radar_test;

namespace {

struct Budget {
  double median = 0.0;
  RadarScanStats stats;  // of the median scan
};

Budget median_points(const World& world, const RadarConfig& cfg, const Iso3& T_B_R, double speed_mps,
                     double height_m, int scans) {
  const double duration = 60.0;
  const Trajectory traj = route_trajectory(world.route, speed_mps, height_m, duration);
  const RadarModel radar(cfg, world, T_B_R);
  std::vector<std::pair<std::size_t, RadarScanStats>> counts;
  for (int k = 0; k < scans; ++k) {
    const double t = 1.0 + (duration - 2.0) * k / std::max(1, scans - 1);
    Rng rng = Rng::stream(3, "radar").child(static_cast<std::uint64_t>(k));
    RadarScanStats st;
    const RadarScan scan = radar.simulate_scan(traj, static_cast<std::uint32_t>(k), t, rng, &st);
    counts.emplace_back(scan.points.size(), st);
  }
  std::sort(counts.begin(), counts.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::cout << "points per scan:";
  for (const auto& c : counts) std::cout << ' ' << c.first;
  std::cout << '\n';
  const auto& mid = counts[counts.size() / 2];
  return {static_cast<double>(mid.first), mid.second};
}

}  // namespace

TEST(RadarPointBudget, HuginInTheMineGivesFiveToFifteenThousandPoints) {
  const World mine = make_mine(MineParams::short_variant(), 1);
  // Roof rig of the pickup: 2.0 m above the floor, looking ahead.
  const Budget b = median_points(mine, radar_preset("hugin_a3"), mount(Vec3(1.0, 0.0, 0.3)), 5.0, 1.7, 9);
  std::cout << "hugin_a3 mine: median " << b.median << " points, " << b.stats.hits << " hits of " << b.stats.rays
            << " rays, " << b.stats.clutter << " clutter, " << b.stats.ghosts << " ghosts\n";
  EXPECT_GE(b.median, 5000.0);
  EXPECT_LE(b.median, 15000.0);
}

TEST(RadarPointBudget, EagleInTheCarParkGivesTwoToEightThousandPoints) {
  const World carpark = make_carpark(CarparkParams::short_variant(), 1);
  // Hand-pushed trolley: radar 1.0 m above the ground.
  const Budget b = median_points(carpark, radar_preset("oculii_eagle"), mount(Vec3(0.3, 0.0, 0.0)), 1.0, 1.0, 9);
  std::cout << "oculii_eagle carpark: median " << b.median << " points, " << b.stats.hits << " hits of "
            << b.stats.rays << " rays, " << b.stats.clutter << " clutter, " << b.stats.ghosts << " ghosts, "
            << b.stats.sidelobes << " sidelobes\n";
  EXPECT_GE(b.median, 2000.0);
  EXPECT_LE(b.median, 8000.0);
}
