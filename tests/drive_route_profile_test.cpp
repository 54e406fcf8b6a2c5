// The drivable path and the speed profile built from a world's route.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/drive_worlds.hpp"
#include "drive/route_path.hpp"
#include "drive/speed_profile.hpp"

namespace raydar {
namespace {

TEST(RoutePath, StraightRouteStaysStraightWithZeroCurvature) {
  const Route r = test::filleted_route({{0, 0}, {50, 0}}, 5.0, 5.0, 2.0);
  const RoutePath p = RoutePath::from_route(r);
  EXPECT_NEAR(p.length_m(), 50.0, 1e-9);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p.p_W(i).y(), 0.0, 1e-12);
    EXPECT_NEAR(p.curvature(i), 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(p.start_hold_s(), 2.0);
}

TEST(RoutePath, FilletArcHasCurvatureOneOverRadiusAndSignedLeft) {
  const double R = 15.0;
  const Route r = test::filleted_route({{0, 0}, {60, 0}, {60, 60}}, R, 5.0, 0.0);
  const RoutePath p = RoutePath::from_route(r);
  // Mid-arc, away from the smoothed curvature steps at the arc ends.
  double kmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) kmax = std::max(kmax, p.curvature(i));
  EXPECT_NEAR(kmax, 1.0 / R, 0.02 / R);
  double lat = 0.0;
  const double s = p.project(Vec3(30.0, 0.7, 0.0), 30.0, 10.0, lat);
  EXPECT_NEAR(s, 30.0, 1e-6);
  EXPECT_NEAR(lat, 0.7, 1e-9);  // left of the eastbound leg is positive
  p.project(Vec3(30.0, -0.4, 0.0), 30.0, 10.0, lat);
  EXPECT_NEAR(lat, -0.4, 1e-9);
}

TEST(RoutePath, TooFewPointsIsADataError) {
  Route r;
  r.points.resize(1);
  EXPECT_THROW(RoutePath::from_route(r), DataError);
}

TEST(SpeedProfile, RespectsTargetLateralAccelerationAndAccelerationLimits) {
  const double R = 10.0;
  Route r = test::filleted_route({{0, 0}, {80, 0}, {80, 80}}, R, 6.0, 0.0);
  r.points[40].stop = true;  // a stop marker on the first leg
  r.points[40].stop_s = 4.0;
  const RoutePath p = RoutePath::from_route(r);
  const SpeedLimits lim{8.0, 1.0, 1.5, 1.2};
  const SpeedProfile sp = SpeedProfile::make(p, lim);
  ASSERT_EQ(p.stops().size(), 1u);
  EXPECT_NEAR(p.stops()[0].s_m, 40.0, 0.3);
  const auto& v2 = sp.v2();
  double vmax = 0.0, worst_lat = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    vmax = std::max(vmax, std::sqrt(v2[i]));
    worst_lat = std::max(worst_lat, v2[i] * std::abs(p.curvature(i)));
    if (i + 1 < p.size()) {
      const double a = 0.5 * (v2[i + 1] - v2[i]) / (p.s(i + 1) - p.s(i));
      EXPECT_LE(a, lim.max_accel_mps2 + 1e-9);
      EXPECT_GE(a, -lim.max_decel_mps2 - 1e-9);
    }
  }
  EXPECT_NEAR(vmax, 6.0, 1e-9);  // the route's target, below the vehicle's 8 m/s
  EXPECT_LE(worst_lat, lim.max_lateral_accel_mps2 + 1e-9);
  EXPECT_NEAR(worst_lat, lim.max_lateral_accel_mps2, 0.05);  // the turn is taken at the limit
  EXPECT_DOUBLE_EQ(sp.speed(0.0), 0.0);
  EXPECT_NEAR(sp.speed(p.stops()[0].s_m), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(sp.speed(p.length_m()), 0.0);
  // Constant acceleration from standstill: v = √(2 a s) early on.
  EXPECT_NEAR(sp.speed(2.0), std::sqrt(2.0 * 1.0 * 2.0), 1e-6);
}

}  // namespace
}  // namespace raydar
