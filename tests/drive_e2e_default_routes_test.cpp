// Each preset over the whole default route of its world (seed 1), physics only: the vehicle never
// touches a wall or an obstacle with its body, and its overall average speed is the study's within
// 10 %. A body contact is a wall scrape: it puts a spike of hundreds of m/s² into the truth (the
// junction chambers of the mine were widened for it: docs/WORLDS.md). Short variants are checked in
// drive_worlds_test.cpp; these take ~5–10 s each.
#include <gtest/gtest.h>

#include <cstdio>

#include "drive/drive.hpp"
#include "worlds/world_config.hpp"

namespace raydar {
namespace {

struct DefaultRoute {
  const char* kind;
  const char* preset;
  double study_kmh;  // the study's average over the whole drive
};

class DriveDefaultRoute : public ::testing::TestWithParam<DefaultRoute> {};

TEST_P(DriveDefaultRoute, NoBodyContactAndTheStudysAverageSpeed) {
  const DefaultRoute c = GetParam();
  const Config cfg = Config::from_string(std::string("world: {kind: ") + c.kind + "}\nvehicle: {preset: " + c.preset + "}\n",
                                         "default.yaml");
  const World world = make_world(cfg.root().section("world"), 1);
  const VehicleConfig vehicle = parse_vehicle_config(cfg.root().section_with_preset("vehicle", "vehicle"));
  const DriveResult r = drive(world, vehicle, 1);
  const DriveStats& s = r.stats;
  std::printf("%s/%s: %.1f m in %.1f s, mean %.2f km/h, contacts %zu, fit a max %.3g m/s²\n", c.kind, c.preset,
              r.distance_m, r.duration_s, 3.6 * s.mean_speed_mps, s.body_contact_steps, s.accel_fit_max_mps2);
  EXPECT_EQ(s.body_contact_steps, 0u) << "first contact at t = " << s.first_body_contact_t << " s";
  // Without contacts the truth is smooth: the spline's acceleration stays within a few m/s² of
  // Bullet's velocity differences (bumps and potholes), not hundreds.
  EXPECT_LT(s.accel_fit_max_mps2, 10.0);
  EXPECT_NEAR(3.6 * s.mean_speed_mps, c.study_kmh, 0.1 * c.study_kmh);
}

INSTANTIATE_TEST_SUITE_P(Sites, DriveDefaultRoute,
                         ::testing::Values(DefaultRoute{"mine", "pickup", 21.0},
                                           DefaultRoute{"forest", "wheel_loader", 13.6},
                                           DefaultRoute{"carpark", "trolley", 3.6}),
                         [](const auto& info) { return std::string(info.param.kind); });

}  // namespace
}  // namespace raydar
