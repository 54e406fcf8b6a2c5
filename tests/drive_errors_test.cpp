// Bad input gives clear errors that say what and where, never a car silently driving into a wall.
#include <gtest/gtest.h>

#include "tests/support/drive_worlds.hpp"
#include "drive/drive.hpp"

namespace raydar {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(DriveErrors, TurnTighterThanTheVehicleCanSteerIsAUsageErrorSayingWhere) {
  // 4 m fillets: the pickup needs 5.3 m (3.085 m / tan 30°).
  const Route r = test::filleted_route({{0, 0}, {40, 0}, {40, 40}}, 4.0, 5.0, 1.0);
  const World w = test::flat_world(r);
  EXPECT_THROW(drive(w, vehicle_preset("pickup"), 1), UsageError);
  const std::string m = message_of([&] { drive(w, vehicle_preset("pickup"), 1); });
  // The path is the route lightly smoothed (σ = 1 m), which widens a 4 m fillet to just under 5 m.
  EXPECT_NE(m.find("radius of 4."), std::string::npos) << m;
  EXPECT_NE(m.find("cannot turn tighter than 5.34 m"), std::string::npos) << m;
  EXPECT_NE(m.find("at s="), std::string::npos) << m;
  EXPECT_NE(m.find("position (3"), std::string::npos) << m;  // the arc is near (36..40, 0..4)
  EXPECT_NE(m.find("pickup"), std::string::npos) << m;
  // The trolley turns on 0.83 m and takes the same route.
  EXPECT_NO_THROW(drive(w, vehicle_preset("trolley"), 1));
}

TEST(DriveErrors, VehicleLeavingTheRouteStopsTheRunWithWhere) {
  // On ice (friction 0.05) a 6 m/s turn on 12 m slides the pickup off the route.
  const Route r = test::filleted_route({{0, 0}, {60, 0}, {60, 60}}, 12.0, 6.0, 1.0);
  const World w = test::flat_world(r);
  const Config cfg = Config::from_string(
      "vehicle:\n  preset: pickup\n  friction_slip: 0.05\n  max_lateral_accel_mps2: 5.0\n", "ice.yaml");
  const VehicleConfig ice = parse_vehicle_config(cfg.root().section_with_preset("vehicle", "vehicle"));
  EXPECT_THROW(drive(w, ice, 1), DataError);
  const std::string m = message_of([&] { drive(w, ice, 1); });
  EXPECT_NE(m.find("left the route at t="), std::string::npos) << m;
  EXPECT_NE(m.find("route s="), std::string::npos) << m;
  EXPECT_NE(m.find("position ("), std::string::npos) << m;
  EXPECT_NE(m.find("max_lateral_deviation_m = 1"), std::string::npos) << m;
}

TEST(DriveErrors, NoFloorUnderTheStartIsADataError) {
  const Route r = test::filleted_route({{0, 0}, {40, 0}}, 5.0, 5.0, 1.0);
  World w = test::flat_world(r);
  w.mesh = test::grid_floor(100, 140, -10, 10, 5.0);  // the floor is elsewhere
  const std::string m = message_of([&] { drive(w, vehicle_preset("pickup"), 1); });
  EXPECT_NE(m.find("no floor under the route start"), std::string::npos) << m;
}

TEST(DriveErrors, AStepTooHighForTheTrolleyIsReportedAsStuckWithWhere) {
  // A 0.3 m kerb across the route at x = 20: above the trolley's 0.12 m body clearance.
  Route r = test::filleted_route({{0, 0}, {40, 0}}, 5.0, 1.0, 1.0);
  World w = test::flat_world(r, 5.0);
  w.mesh = test::grid_floor(-5, 45, -5, 5, 0.05, [](double x, double) { return x > 20.0 ? 0.3 : 0.0; }, 1.0);
  const std::string m = message_of([&] { drive(w, vehicle_preset("trolley"), 1); });
  EXPECT_NE(m.find("stuck at t="), std::string::npos) << m;
  EXPECT_NE(m.find("route s=1"), std::string::npos) << m;
}

}  // namespace
}  // namespace raydar
