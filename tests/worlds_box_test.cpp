// The box room: closed, normals inwards, route along the axis.
#include <gtest/gtest.h>

#include "tests/support/raycast.hpp"
#include "worlds/box.hpp"

namespace raydar {
namespace {

TEST(BoxWorld, EveryRayFromInsideHitsAFrontFacingWallAtTheRightDistance) {
  BoxParams p;
  const World w = make_box(p, 0);
  const test::RayCaster caster(w.mesh);
  const Vec3 o(1.0, -0.5, 1.2);
  for (const Vec3& d : test::sphere_directions(500)) {
    const auto h = caster.cast(o, d);
    ASSERT_TRUE(h.hit);
    EXPECT_LT(caster.normal(h.tri).dot(d), 0.0);
    // Exact distance to the nearest of the six planes along d.
    double t = 1e9;
    const Vec3 lo(-0.5 * p.length_m, -0.5 * p.width_m, 0.0), hi(0.5 * p.length_m, 0.5 * p.width_m, p.height_m);
    for (int k = 0; k < 3; ++k) {
      if (d[k] > 1e-12) t = std::min(t, (hi[k] - o[k]) / d[k]);
      if (d[k] < -1e-12) t = std::min(t, (lo[k] - o[k]) / d[k]);
    }
    EXPECT_NEAR(h.t, t, 1e-4);
  }
}

TEST(BoxWorld, RouteRunsAlongTheAxisWithClearanceFromTheEndWalls) {
  BoxParams p;
  p.length_m = 30.0;
  p.wall_clearance_m = 3.0;
  const World w = make_box(p, 0);
  EXPECT_NEAR(w.route.length_m(), 24.0, 1e-9);
  EXPECT_NEAR(w.route.points.front().p_W.x(), -12.0, 1e-12);
  EXPECT_TRUE(w.route.points.front().stop);
  for (const RoutePoint& rp : w.route.points) EXPECT_DOUBLE_EQ(rp.p_W.y(), 0.0);
}

}  // namespace
}  // namespace raydar
