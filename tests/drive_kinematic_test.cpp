// The kinematic vehicle: exact route following with the profile's time law, and its truth.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/drive_worlds.hpp"
#include "drive/drive.hpp"
#include "drive/route_path.hpp"
#include "drive/speed_profile.hpp"

namespace raydar {
namespace {

struct KinematicLoop : ::testing::Test {
  static void SetUpTestSuite() {
    route = new Route(test::filleted_route({{0, 0}, {60, 0}, {60, 40}, {0, 40}}, 10.0, 5.0, 4.0));
    world = new World(test::flat_world(*route));
    cfg = new VehicleConfig(vehicle_preset("kinematic"));
    result = new DriveResult(drive(*world, *cfg, 7));
  }
  static void TearDownTestSuite() {
    delete result;
    delete cfg;
    delete world;
    delete route;
  }
  static Route* route;
  static World* world;
  static VehicleConfig* cfg;
  static DriveResult* result;
};
Route* KinematicLoop::route = nullptr;
World* KinematicLoop::world = nullptr;
VehicleConfig* KinematicLoop::cfg = nullptr;
DriveResult* KinematicLoop::result = nullptr;

TEST_F(KinematicLoop, FollowsTheRouteExactlyAtCgHeight) {
  const RoutePath path = RoutePath::from_route(*route);
  double worst = 0.0, s = 0.0;
  for (double t = 0.0; t <= result->truth.t_end(); t += 0.05) {
    const StampedPose p = result->truth.pose(t);
    double lat = 0.0;
    s = path.project(p.p_W, s, 20.0, lat);
    worst = std::max(worst, std::abs(lat));
    EXPECT_NEAR(p.p_W.z(), cfg->cg_height_m, 1e-9);
  }
  EXPECT_LT(worst, 0.002);  // the spline through 400 Hz poses of the path
}

TEST_F(KinematicLoop, SpeedStatisticsMatchTheProfile) {
  const RoutePath path = RoutePath::from_route(*route);
  const SpeedProfile sp = SpeedProfile::make(
      path, SpeedLimits{cfg->max_speed_mps, cfg->max_accel_mps2, cfg->max_decel_mps2, cfg->max_lateral_accel_mps2});
  // Duration = start hold + the profile's moving time + end hold, to a step.
  EXPECT_NEAR(result->duration_s, 4.0 + sp.moving_time_s() + cfg->driver.end_standstill_s, 1.0 / cfg->step_hz);
  EXPECT_NEAR(result->distance_m, path.length_m(), 0.01);
  EXPECT_NEAR(result->stats.max_speed_mps, 5.0, 0.01);
  // The truth's speed at arc length s is the profile's.
  double s = 0.0, worst = 0.0;
  for (double t = 4.5; t < result->duration_s - 4.0; t += 0.1) {
    const TrajectoryState st = result->truth.state(t);
    double lat;
    s = path.project(st.p_W, s, 20.0, lat);
    worst = std::max(worst, std::abs(st.v_W.norm() - sp.speed(s)));
  }
  EXPECT_LT(worst, 0.01);
}

TEST_F(KinematicLoop, StandstillAtStartHasZeroVelocityAndPlusGSpecificForce) {
  for (double t = 0.0; t < 3.9; t += 0.01) {
    const TrajectoryState st = result->truth.state(t);
    EXPECT_LT(st.v_W.norm(), 1e-12) << t;
    const Vec3 f_B = st.q_W_B.conjugate() * (st.a_W - gravity_W());
    EXPECT_NEAR(f_B.z(), kGravity, 1e-9);
    EXPECT_NEAR(f_B.head<2>().norm(), 0.0, 1e-9);
  }
}

TEST_F(KinematicLoop, SplineAccelerationMatchesStepVelocityDifferences) {
  const DriveStats& s = result->stats;
  EXPECT_LT(s.velocity_fit_max_mps, 1e-3);
  EXPECT_LT(s.accel_fit_rms_mps2, 0.02);
  EXPECT_LT(s.accel_fit_max_mps2, 0.5);  // at the profile's acceleration steps
}

}  // namespace
}  // namespace raydar
