// The car park: the route rectangle in the aisles, clear of cars and buildings, on asphalt;
// pedestrians moving for the whole drive, never on the route; determinism.
#include <gtest/gtest.h>

#include <set>

#include "tests/support/raycast.hpp"
#include "worlds/carpark.hpp"
#include "worlds/materials.hpp"

namespace raydar {
namespace {

struct Park {
  CarparkParams params;
  World world = make_carpark(params, 5);
  test::RayCaster caster{world.mesh};
};

const Park& park() {
  static const Park p;
  return p;
}

TEST(Carpark, RouteIsTheRoundedRectangleDrivenLapsTimes) {
  const auto& p = park();
  const double R = p.params.corner_radius_m;
  const double lap = 2 * (p.params.rect_length_m + p.params.rect_width_m) - (8 - 2 * M_PI) * R;
  EXPECT_NEAR(p.world.route.length_m(), p.params.laps * lap, 0.05);
  EXPECT_TRUE(p.world.route.points.front().stop);
  for (const RoutePoint& rp : p.world.route.points) EXPECT_DOUBLE_EQ(rp.target_speed_mps, 1.0);
  EXPECT_NEAR(make_carpark(CarparkParams::short_variant(), 5).route.length_m(), lap, 0.05);
}

TEST(Carpark, RouteRunsOnAsphaltWithClearanceForATrolley) {
  const auto& p = park();
  double closest = 1e9;
  for (std::size_t i = 0; i < p.world.route.points.size(); i += 2) {
    const Vec3 o = p.world.route.points[i].p_W;
    const auto down = p.caster.cast(o + Vec3(0, 0, 1.0), Vec3(0, 0, -1));
    ASSERT_TRUE(down.hit);
    EXPECT_NEAR(down.t, 1.0, 1e-4);
    EXPECT_EQ(p.world.mesh.material[down.tri], mid(MaterialId::Asphalt));
    for (double z : {0.3, 1.0, 1.6})
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * M_PI * k / 16;
        const auto h = p.caster.cast(o + Vec3(0, 0, z), Vec3(std::cos(a), std::sin(a), 0));
        if (h.hit) closest = std::min(closest, h.t);
      }
  }
  EXPECT_GT(closest, 1.5);
}

TEST(Carpark, FacadesParkedCarsLampsAndTreesAreThere) {
  const auto& p = park();
  const std::set<std::uint16_t> mats(p.world.mesh.material.begin(), p.world.mesh.material.end());
  for (MaterialId id : {MaterialId::Asphalt, MaterialId::Concrete, MaterialId::Glass, MaterialId::Metal, MaterialId::Rubber,
                        MaterialId::Wood, MaterialId::Foliage})
    EXPECT_TRUE(mats.count(mid(id))) << standard_materials()[mid(id)].name;
  // Looking sideways from the route start, the radar sees a car or a building within 40 m.
  const Vec3 o = p.world.route.points.front().p_W + Vec3(0, 0, 1.0);
  for (const Vec3& d : {Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0)}) {
    const auto h = p.caster.cast(o, d);
    ASSERT_TRUE(h.hit);
    EXPECT_LT(h.t, 40.0);
  }
}

TEST(Carpark, PedestriansMoveForTheWholeDriveAndKeepOffTheRoute) {
  const auto& p = park();
  ASSERT_EQ(p.world.actors.size(), static_cast<std::size_t>(p.params.pedestrians));
  const double drive_s = p.world.route.length_m() / p.params.cruise_speed_mps + p.params.start_standstill_s;
  std::set<std::uint32_t> ids;
  for (const Actor& a : p.world.actors) {
    ids.insert(a.object_id);
    EXPECT_GE(a.object_id, 1u);
    EXPECT_GT(a.mesh.triangle_count(), 0u);
    EXPECT_LE(a.trajectory.t_begin(), 0.0);
    EXPECT_GE(a.trajectory.t_end(), drive_s);
    double travelled = 0.0, closest = 1e9;
    Vec3 prev = a.trajectory.pose(0.0).p_W;
    for (double t = 1.0; t <= drive_s; t += 1.0) {
      const Vec3 q = a.trajectory.pose(t).p_W;
      travelled += (q - prev).norm();
      prev = q;
      if (std::fmod(t, 5.0) == 0.0)
        for (const RoutePoint& rp : p.world.route.points) closest = std::min(closest, (rp.p_W - q).head<2>().norm());
    }
    EXPECT_GT(travelled / drive_s, 0.7);  // walking, ~1–1.5 m/s
    EXPECT_LT(travelled / drive_s, 1.8);
    EXPECT_GT(closest, 1.5);
  }
  EXPECT_EQ(ids.size(), p.world.actors.size());
}

TEST(Carpark, SameSeedSameWorldOtherSeedOtherWorld) {
  const auto& p = park();
  EXPECT_EQ(world_hash(make_carpark(p.params, 5)), world_hash(p.world));
  EXPECT_NE(world_hash(make_carpark(p.params, 6)), world_hash(p.world));
}

}  // namespace
}  // namespace raydar
