// Each preset on the short variant of its world (seed 1): stays on the route, drives at the study's
// average speed once under way, stands still at the start, and its truth fits the integrator.
#include <gtest/gtest.h>

#include <cstdio>

#include "drive/drive.hpp"
#include "worlds/world_config.hpp"

namespace raydar {
namespace {

struct WorldCase {
  const char* kind;
  const char* preset;
  double study_kmh;        // the study's average speed on this site
  double max_lateral_m;
};

class DriveOnWorld : public ::testing::TestWithParam<WorldCase> {};

TEST_P(DriveOnWorld, ShortVariantStaysOnRouteAtTheStudysSpeed) {
  const WorldCase c = GetParam();
  const Config cfg = Config::from_string(std::string("world: {kind: ") + c.kind + ", variant: short}\nvehicle: {preset: " +
                                             c.preset + "}\n",
                                         "short.yaml");
  const World world = make_world(cfg.root().section("world"), 1);
  const VehicleConfig vehicle = parse_vehicle_config(cfg.root().section_with_preset("vehicle", "vehicle"));
  const DriveResult r = drive(world, vehicle, 1);
  const DriveStats& s = r.stats;
  std::printf("%s/%s: %.1f m in %.1f s, mean %.2f km/h (%.2f moving), lateral rms %.3f max %.3f m, fit a rms %.3g max %.3g m/s²\n",
              c.kind, c.preset, r.distance_m, r.duration_s, 3.6 * s.mean_speed_mps, 3.6 * s.moving_mean_speed_mps,
              s.lateral_rms_m, s.lateral_max_m, s.accel_fit_rms_mps2, s.accel_fit_max_mps2);

  EXPECT_LT(s.lateral_max_m, c.max_lateral_m);
  EXPECT_EQ(s.body_contact_steps, 0u);
  EXPECT_NEAR(r.distance_m, world.route.length_m(), 0.02 * world.route.length_m());
  // A short route is dominated by its start standstill, so its average once under way is compared
  // with the study's (the full routes' overall averages are in docs/VEHICLES.md).
  const double under_way_s = r.duration_s - s.start_standstill_s - vehicle.driver.end_standstill_s;
  EXPECT_NEAR(3.6 * r.distance_m / under_way_s, c.study_kmh, 0.1 * c.study_kmh);
  EXPECT_GT(s.start_standstill_s, 1.0);
  EXPECT_LT(s.start_standstill_max_speed_mps, 1e-4);
  EXPECT_LT(s.velocity_fit_max_mps, 5e-3);
  EXPECT_LT(s.accel_fit_rms_mps2, 0.1 * s.accel_rms_mps2);
}

INSTANTIATE_TEST_SUITE_P(Sites, DriveOnWorld,
                         ::testing::Values(WorldCase{"mine", "pickup", 21.0, 0.5},
                                           WorldCase{"forest", "wheel_loader", 13.6, 0.5},
                                           WorldCase{"carpark", "trolley", 3.6, 0.1}),
                         [](const auto& info) { return std::string(info.param.kind); });

}  // namespace
}  // namespace raydar
