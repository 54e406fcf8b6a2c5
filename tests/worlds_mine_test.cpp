// The procedural mine: closed tunnels around the route, a drivable floor, clearance, the long
// straight without side openings, route length and speeds, determinism.
#include <gtest/gtest.h>

#include <set>

#include "tests/support/raycast.hpp"
#include "worlds/materials.hpp"
#include "worlds/mesh_builder.hpp"
#include "worlds/mine.hpp"

namespace raydar {
namespace {

using test::RayCaster;

struct ShortMine {
  MineParams params = MineParams::short_variant();
  World world = make_mine(params, 1);
  RayCaster caster{world.mesh};
};

const ShortMine& short_mine() {
  static const ShortMine m;
  return m;
}

TEST(MineShort, RaysFromRouteInAllDirectionsHitTheMeshWithinTheNetwork) {
  const auto& m = short_mine();
  Vec3 lo, hi;
  mesh_bounds(m.world.mesh, lo, hi);
  const double bound = (hi - lo).norm();
  const auto dirs = test::sphere_directions(96);
  std::size_t rays = 0, missed = 0, back_faces = 0;
  for (std::size_t i = 0; i < m.world.route.points.size(); i += 8) {
    const Vec3 o = m.world.route.points[i].p_W + Vec3(0, 0, 1.5);
    for (const Vec3& d : dirs) {
      const auto h = m.caster.cast(o, d);
      ++rays;
      if (!h.hit || h.t > bound) {
        ++missed;
        continue;
      }
      if (m.caster.normal(h.tri).dot(d) > 0.0) ++back_faces;
    }
  }
  EXPECT_GT(rays, 4000u);
  EXPECT_EQ(missed, 0u) << "rays escaped the tunnels";
  // Normals face the free space: every surface seen from the route shows its front.
  EXPECT_EQ(back_faces, 0u);
}

TEST(MineShort, FloorIsUnderEveryRoutePointAndFacesUp) {
  const auto& m = short_mine();
  double worst = 0.0;
  for (const RoutePoint& rp : m.world.route.points) {
    const auto h = m.caster.cast(rp.p_W + Vec3(0, 0, 1.0), Vec3(0, 0, -1));
    ASSERT_TRUE(h.hit);
    worst = std::max(worst, std::abs(h.t - 1.0));
    EXPECT_GT(m.caster.normal(h.tri).z(), 0.7);
    EXPECT_EQ(m.world.mesh.material[h.tri], mid(MaterialId::Gravel));
  }
  // Ruts, potholes and bumps move the floor by at most ~0.15 m from the nominal route height.
  EXPECT_LT(worst, 0.2);
  EXPECT_GT(worst, 0.01) << "the floor should not be perfectly flat";
}

TEST(MineShort, WallsStayMoreThanHalfAVehicleWidthFromTheRoute) {
  const auto& m = short_mine();
  double closest = 1e9;
  for (std::size_t i = 0; i < m.world.route.points.size(); i += 2) {
    for (double h : {0.6, 1.5, 2.2})
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * M_PI * k / 16;
        const auto hit = m.caster.cast(m.world.route.points[i].p_W + Vec3(0, 0, h), Vec3(std::cos(a), std::sin(a), 0));
        if (hit.hit) closest = std::min(closest, hit.t);
      }
  }
  EXPECT_GT(closest, 1.25);  // pickup half width ~1 m plus margin
}

// Longest run of route points whose plan (x, y) stays within 0.25 m of one straight line.
double longest_straight(const Route& r, std::size_t& first, std::size_t& last) {
  double best = 0.0;
  std::size_t i = 0;
  while (i + 1 < r.points.size()) {
    std::size_t j = i + 1;
    while (j + 1 < r.points.size()) {
      const Eigen::Vector2d a = r.points[i].p_W.head<2>(), b = r.points[j + 1].p_W.head<2>();
      const Eigen::Vector2d d = (b - a).normalized();
      bool ok = true;
      for (std::size_t k = i + 1; k <= j && ok; ++k) {
        const Eigen::Vector2d q = r.points[k].p_W.head<2>() - a;
        ok = std::abs(d.x() * q.y() - d.y() * q.x()) < 0.25;
      }
      if (!ok) break;
      ++j;
    }
    const double len = (r.points[j].p_W - r.points[i].p_W).head<2>().norm();
    if (len > best) {
      best = len;
      first = i;
      last = j;
    }
    i = j;
  }
  return best;
}

TEST(MineShort, RouteHasRequestedLengthStandstillAndALongStraightWithoutOpenings) {
  const auto& m = short_mine();
  const Route& r = m.world.route;
  EXPECT_NEAR(r.length_m(), m.params.route_length_m, 1.0);
  EXPECT_TRUE(r.points.front().stop);
  EXPECT_DOUBLE_EQ(r.points.front().stop_s, 15.0);
  std::size_t a = 0, b = 0;
  const double straight = longest_straight(r, a, b);
  EXPECT_GE(straight, 200.0);
  // No side openings: beyond the junction zones the walls are ~width/2 away on both sides.
  double widest = 0.0;
  for (std::size_t i = a + 20; i + 20 < b; ++i) {
    const Vec3 h = test::route_heading(r, i), left(-h.y(), h.x(), 0.0);
    for (double s : {-1.0, 1.0}) {
      const auto hit = m.caster.cast(r.points[i].p_W + Vec3(0, 0, 1.5), s * left);
      ASSERT_TRUE(hit.hit);
      widest = std::max(widest, hit.t);
    }
  }
  EXPECT_LT(widest, 0.5 * m.params.width_m + 0.5);
}

TEST(MineShort, SpeedsRespectCruiseAndLateralAccelerationAndGradesAreGentle) {
  const auto& m = short_mine();
  const Route& r = m.world.route;
  for (std::size_t i = 1; i + 1 < r.points.size(); ++i) {
    const double v = r.points[i].target_speed_mps;
    EXPECT_GT(v, 0.0);
    EXPECT_LE(v, m.params.cruise_speed_mps + 1e-9);
    // Curvature from three consecutive points (Menger): κ = 4·area / (|ab|·|bc|·|ca|).
    const Vec3 a = r.points[i - 1].p_W, b = r.points[i].p_W, c = r.points[i + 1].p_W;
    const double k = 2.0 * (b - a).cross(c - a).norm() / ((b - a).norm() * (c - b).norm() * (c - a).norm());
    EXPECT_LE(v * v * k, m.params.lateral_accel_mps2 * 1.1 + 1e-6) << "at point " << i;
  }
  for (std::size_t i = 5; i < r.points.size(); ++i) {
    const Vec3 d = r.points[i].p_W - r.points[i - 5].p_W;
    EXPECT_LE(std::abs(d.z()) / d.head<2>().norm(), 1.0 / 7.0 + 1e-6);
  }
}

TEST(MineShort, HasClutterMaterialsBesidesRockAndGravel) {
  const auto& m = short_mine();
  const std::set<std::uint16_t> mats(m.world.mesh.material.begin(), m.world.mesh.material.end());
  for (MaterialId id : {MaterialId::Rock, MaterialId::Gravel, MaterialId::Metal, MaterialId::Plastic, MaterialId::Rubber})
    EXPECT_TRUE(mats.count(mid(id))) << standard_materials()[mid(id)].name;
  EXPECT_GT(m.world.mesh.triangle_count(), 100000u);
}

TEST(MineShort, SameSeedSameWorldOtherSeedOtherWorld) {
  const auto& m = short_mine();
  const World again = make_mine(m.params, 1);
  EXPECT_EQ(world_hash(again), world_hash(m.world));
  const World other = make_mine(m.params, 2);
  EXPECT_NE(world_hash(other), world_hash(m.world));
}

TEST(MineDefault, RouteIs4500mWithA15sStartAndTargetsAllowingA21kmhAverage) {
  const MineParams p;
  const World w = make_mine(p, 7);
  const Route& r = w.route;
  EXPECT_NEAR(r.length_m(), 4500.0, 1.0);
  EXPECT_DOUBLE_EQ(r.points.front().stop_s, 15.0);
  double time_s = 0.0;
  for (std::size_t i = 1; i < r.points.size(); ++i)
    time_s += (r.points[i].p_W - r.points[i - 1].p_W).norm() / r.points[i].target_speed_mps;
  const double mean_kmh = 3.6 * r.length_m() / time_s;
  // Driving at the targets (without the accelerations a vehicle needs) must be a little faster
  // than the study's 21 km/h average, and not absurdly so.
  EXPECT_GT(mean_kmh, 22.0);
  EXPECT_LT(mean_kmh, 28.5);
  std::size_t a = 0, b = 0;
  EXPECT_GE(longest_straight(r, a, b), 280.0);
  EXPECT_LT(w.mesh.triangle_count(), 2500000u);
}

}  // namespace
}  // namespace raydar
