// Vehicle presets parse to plausible machines; bad vehicle input is a clear error.
#include <gtest/gtest.h>

#include <cmath>

#include "drive/vehicle_config.hpp"

namespace raydar {
namespace {

TEST(VehiclePresets, PickupMatchesAHiluxWithTheRadarOnTheRoofPitchedDown) {
  const VehicleConfig c = vehicle_preset("pickup");
  EXPECT_EQ(c.model, VehicleModel::Bullet);
  EXPECT_EQ(c.steering, SteeringKind::Ackermann);
  EXPECT_DOUBLE_EQ(c.mass_kg, 2300.0);
  EXPECT_DOUBLE_EQ(c.wheelbase_m, 3.085);
  // Radar ≥ 1.8 m above the ground (roof), boresight tilted down by 5°.
  EXPECT_GT(c.mounts.T_B_radar.translation().z() + c.cg_height_m, 1.8);
  const Vec3 boresight_B = c.mounts.T_B_radar.linear() * Vec3::UnitX();
  EXPECT_NEAR(std::asin(-boresight_B.z()) * 180.0 / M_PI, 5.0, 1e-9);
  EXPECT_NEAR(boresight_B.y(), 0.0, 1e-12);
  // Minimum turning radius of the rear axle for 30° of steer: 3.085 / tan 30°.
  EXPECT_NEAR(c.min_turn_radius_m(), 3.085 / std::tan(M_PI / 6), 1e-9);
}

TEST(VehiclePresets, WheelLoaderIsHeavyArticulatedAndOnStiffTyres) {
  const VehicleConfig c = vehicle_preset("wheel_loader");
  EXPECT_EQ(c.steering, SteeringKind::Articulated);
  EXPECT_GE(c.mass_kg, 20000.0);
  EXPECT_TRUE(c.four_wheel_drive);
  // Tyre compliance: static deflection m g / (4 K) of a few centimetres.
  const double sag = c.mass_kg * kGravity / (4.0 * c.suspension.stiffness_npm);
  EXPECT_GT(sag, 0.03);
  EXPECT_LT(sag, 0.10);
  // Articulated: the axle mid-point turns on (L/2) / tan(γ/2).
  EXPECT_NEAR(c.min_turn_radius_m(), 0.5 * 3.55 / std::tan(0.5 * 37.0 * M_PI / 180.0), 1e-9);
}

TEST(VehiclePresets, TrolleyAndKinematicParse) {
  const VehicleConfig t = vehicle_preset("trolley");
  EXPECT_LT(t.mass_kg, 100.0);
  EXPECT_LE(t.max_speed_mps, 2.0);
  const VehicleConfig k = vehicle_preset("kinematic");
  EXPECT_EQ(k.model, VehicleModel::Kinematic);
  EXPECT_DOUBLE_EQ(k.step_hz, 400.0);
}

TEST(VehicleConfigErrors, UnknownPresetNamesTheKeyAndTheAllowedPresets) {
  const Config cfg = Config::from_string("vehicle:\n  preset: forklift\n", "scen.yaml");
  try {
    parse_vehicle_config(cfg.root().section_with_preset("vehicle", "vehicle", "pickup"));
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("scen.yaml:2"), std::string::npos) << m;
    EXPECT_NE(m.find("vehicle.preset"), std::string::npos) << m;
    EXPECT_NE(m.find("forklift"), std::string::npos) << m;
    for (const char* p : {"pickup", "wheel_loader", "trolley", "kinematic"}) EXPECT_NE(m.find(p), std::string::npos) << m;
  }
}

TEST(VehicleConfigErrors, StepRateMustDivideIntoTheImuPeriod) {
  const Config cfg = Config::from_string("vehicle:\n  preset: pickup\n  step_hz: 1000\n", "scen.yaml");
  try {
    parse_vehicle_config(cfg.root().section_with_preset("vehicle", "vehicle"));
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle.step_hz"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("multiple of 400"), std::string::npos) << e.what();
  }
}

TEST(VehicleConfigErrors, UserOverridesApplyAndUnknownKeysAreRejected) {
  const Config ok = Config::from_string("vehicle:\n  preset: pickup\n  mass_kg: 2500\n  suspension:\n    damping_ratio: 0.4\n", "s.yaml");
  const VehicleConfig c = parse_vehicle_config(ok.root().section_with_preset("vehicle", "vehicle"));
  EXPECT_DOUBLE_EQ(c.mass_kg, 2500.0);
  EXPECT_DOUBLE_EQ(c.suspension.damping_ratio, 0.4);
  EXPECT_DOUBLE_EQ(c.wheelbase_m, 3.085);
  const Config bad = Config::from_string("vehicle:\n  preset: pickup\n  mass: 2500\n", "s.yaml");
  EXPECT_THROW(parse_vehicle_config(bad.root().section_with_preset("vehicle", "vehicle")), UsageError);
}

}  // namespace
}  // namespace raydar
