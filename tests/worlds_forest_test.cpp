// The forest site: terrain under the route, a clear road corridor, trees at the requested
// density, laps that close, determinism.
#include <gtest/gtest.h>

#include <set>

#include "tests/support/raycast.hpp"
#include "worlds/forest.hpp"
#include "worlds/materials.hpp"
#include "worlds/mesh_builder.hpp"

namespace raydar {
namespace {

struct ShortForest {
  ForestParams params = ForestParams::short_variant();
  World world = make_forest(params, 3);
  test::RayCaster caster{world.mesh};
};

const ShortForest& short_forest() {
  static const ShortForest f;
  return f;
}

TEST(ForestShort, GroundIsUnderEveryRoutePointAndEveryDownwardRayHits) {
  const auto& f = short_forest();
  const auto dirs = test::sphere_directions(64);
  std::size_t missed = 0, back = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < f.world.route.points.size(); ++i) {
    const Vec3 p = f.world.route.points[i].p_W;
    const auto down = f.caster.cast(p + Vec3(0, 0, 1.0), Vec3(0, 0, -1));
    ASSERT_TRUE(down.hit);
    worst = std::max(worst, std::abs(down.t - 1.0));
    EXPECT_EQ(f.world.mesh.material[down.tri], mid(MaterialId::Gravel));
    if (i % 10) continue;
    for (const Vec3& d : dirs) {
      if (d.z() > -0.2) continue;  // outdoors, rays upwards and to the horizon may leave
      const auto h = f.caster.cast(p + Vec3(0, 0, 1.5), d);
      if (!h.hit || h.t > 100.0) ++missed;
      else if (f.caster.normal(h.tri).dot(d) > 0) ++back;
    }
  }
  EXPECT_LT(worst, 0.05);  // the route runs on the road crown
  EXPECT_EQ(missed, 0u);
  EXPECT_EQ(back, 0u);
}

TEST(ForestShort, RoadCorridorIsClearOfTreesRocksAndBuildings) {
  const auto& f = short_forest();
  const double half = 0.5 * f.params.road_width_m;
  double closest = 1e9;
  for (std::size_t i = 0; i < f.world.route.points.size(); i += 2) {
    const Vec3 h = test::route_heading(f.world.route, i), left(-h.y(), h.x(), 0.0);
    for (double s : {-1.0, 1.0})
      for (double z : {1.0, 2.5}) {
        const auto hit = f.caster.cast(f.world.route.points[i].p_W + Vec3(0, 0, z), s * left);
        if (hit.hit) closest = std::min(closest, hit.t);
      }
  }
  // The wheel loader is ~3 m wide: its half width plus a margin must be free.
  EXPECT_GT(closest, half + 0.5);
}

TEST(ForestShort, RouteIsOneClosedLapOfTheRequestedLengthWithGentleGrades) {
  const auto& f = short_forest();
  const Route& r = f.world.route;
  EXPECT_NEAR(r.length_m(), f.params.loop_length_m, 2.0);
  EXPECT_LT((r.points.front().p_W - r.points.back().p_W).norm(), 0.05);
  EXPECT_TRUE(r.points.front().stop);
  EXPECT_GT(r.points.front().stop_s, 0.0);
  for (std::size_t i = 5; i < r.points.size(); ++i) {
    const Vec3 d = r.points[i].p_W - r.points[i - 5].p_W;
    EXPECT_LE(std::abs(d.z()) / d.head<2>().norm(), f.params.road_max_grade + 0.01);
  }
}

TEST(ForestShort, HasTreesRocksYardAndTheirMaterials) {
  const auto& f = short_forest();
  const std::set<std::uint16_t> mats(f.world.mesh.material.begin(), f.world.mesh.material.end());
  for (MaterialId id : {MaterialId::Gravel, MaterialId::Soil, MaterialId::Wood, MaterialId::Foliage, MaterialId::Rock,
                        MaterialId::Metal, MaterialId::Concrete})
    EXPECT_TRUE(mats.count(mid(id))) << standard_materials()[mid(id)].name;
  // Trunks: 8-sided frustums of 32 triangles each → number of trees from the bark triangles.
  const auto bark = std::count(f.world.mesh.material.begin(), f.world.mesh.material.end(), mid(MaterialId::Wood));
  EXPECT_EQ(bark % 32, 0);
  EXPECT_GT(bark / 32, 500);
}

TEST(ForestDefault, TwoLapsOf900mGive1800mAtAbout15kmh) {
  const ForestParams p;
  const World w = make_forest(p, 3);
  EXPECT_NEAR(w.route.length_m(), 1800.0, 3.0);
  // Lap 2 retraces lap 1: the point one lap length after the start is the start.
  double s = 0.0;
  std::size_t i = 1;
  for (; i < w.route.points.size() && s < 900.0 - 0.5; ++i) s += (w.route.points[i].p_W - w.route.points[i - 1].p_W).norm();
  EXPECT_LT((w.route.points[i - 1].p_W - w.route.points.front().p_W).norm(), 1.0);
  for (const RoutePoint& rp : w.route.points) EXPECT_LE(rp.target_speed_mps, 15.0 / 3.6 + 0.05);
}

TEST(ForestShort, SameSeedSameWorldOtherSeedOtherWorld) {
  const auto& f = short_forest();
  EXPECT_EQ(world_hash(make_forest(f.params, 3)), world_hash(f.world));
  EXPECT_NE(world_hash(make_forest(f.params, 4)), world_hash(f.world));
}

}  // namespace
}  // namespace raydar
