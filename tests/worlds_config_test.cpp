// make_world from a scenario's `world:` section: kinds, the short variant, and bad parameters
// reported as UsageErrors that name the key.
#include <gtest/gtest.h>

#include "sim/config.hpp"
#include "tests/support/world_yaml.hpp"
#include "worlds/world_config.hpp"

namespace raydar {
namespace {

using ::raydar::testing::world_from_yaml;

std::string error_of(const std::string& yaml) {
  try {
    world_from_yaml(yaml);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(WorldConfig, BoxKindReadsItsSizeAndMaterials) {
  const World w = world_from_yaml("world: { kind: box, length_m: 12, width_m: 6, height_m: 3, floor_material: asphalt }\n");
  EXPECT_EQ(w.kind, "box");
  EXPECT_NEAR(w.route.length_m(), 12.0 - 2 * 2.0, 1e-9);
  EXPECT_EQ(w.materials[w.mesh.material.front()].name, "asphalt");
}

TEST(WorldConfig, ShortVariantsAreShort) {
  EXPECT_NEAR(world_from_yaml("world: { kind: mine, variant: short, rock_bolts: false }\n").route.length_m(), 400.0, 1.0);
  EXPECT_NEAR(world_from_yaml("world: { kind: forest, variant: short }\n").route.length_m(), 400.0, 2.0);
  const World park = world_from_yaml("world: { kind: carpark, variant: short }\n");
  EXPECT_LT(park.route.length_m(), 200.0);
  EXPECT_GT(park.route.length_m(), 150.0);
}

TEST(WorldConfig, NegativeWidthIsAnErrorNamingTheKey) {
  const std::string e = error_of("world: { kind: mine, variant: short, width_m: -6 }\n");
  EXPECT_NE(e.find("world.width_m"), std::string::npos) << e;
  EXPECT_NE(e.find("test.yaml"), std::string::npos) << e;
}

TEST(WorldConfig, RouteLongerThanTheNetworkGivesIsAnErrorNamingTheKey) {
  const std::string e = error_of("world: { kind: mine, variant: short, route_length_m: 20000 }\n");
  EXPECT_NE(e.find("world.route_length_m"), std::string::npos) << e;
  EXPECT_NE(e.find("network"), std::string::npos) << e;
}

TEST(WorldConfig, UnknownMaterialIsAnErrorListingTheAllowedOnes) {
  const std::string e = error_of("world: { kind: mine, variant: short, wall_material: granite }\n");
  EXPECT_NE(e.find("world.wall_material"), std::string::npos) << e;
  EXPECT_NE(e.find("granite"), std::string::npos) << e;
  EXPECT_NE(e.find("shotcrete"), std::string::npos) << e;
  const std::string b = error_of("world: { kind: box, floor_material: lava }\n");
  EXPECT_NE(b.find("world.floor_material"), std::string::npos) << b;
}

TEST(WorldConfig, UnknownOrMissingKindIsAnError) {
  EXPECT_NE(error_of("world: { kind: volcano }\n").find("world.kind"), std::string::npos);
  EXPECT_NE(error_of("world: { width_m: 5 }\n").find("world.kind"), std::string::npos);
  EXPECT_NE(error_of("world: { kind: mine, variant: tiny }\n").find("world.variant"), std::string::npos);
}

TEST(WorldConfig, OutOfRangeAndInconsistentValuesNameTheirKeys) {
  EXPECT_NE(error_of("world: { kind: mine, variant: short, decline_grade: 0.3 }\n").find("world.decline_grade"), std::string::npos);
  EXPECT_NE(error_of("world: { kind: forest, variant: short, laps: 0 }\n").find("world.laps"), std::string::npos);
  EXPECT_NE(error_of("world: { kind: forest, trunk_diameter_min_m: 0.6, trunk_diameter_max_m: 0.3 }\n").find("trunk_diameter_min_m"),
            std::string::npos);
  EXPECT_NE(error_of("world: { kind: carpark, rect_width_m: 20, aisle_width_m: 12 }\n").find("world.rect_width_m"), std::string::npos);
  EXPECT_NE(error_of("world: { kind: box, length_m: 3 }\n").find("world.wall_clearance_m"), std::string::npos);
}

TEST(WorldConfig, TrafficBadKeysAreErrorsNamingFileLineAndKey) {
  std::string e = error_of("world:\n  kind: mine\n  variant: short\n  traffic: { loaders: -1 }\n");
  EXPECT_NE(e.find("test.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("world.traffic.loaders"), std::string::npos) << e;
  e = error_of("world: { kind: forest, variant: short, traffic: { persons: 2.5 } }\n");
  EXPECT_NE(e.find("world.traffic.persons"), std::string::npos) << e;
  e = error_of("world: { kind: mine, variant: short, traffic: 3 }\n");
  EXPECT_NE(e.find("world.traffic"), std::string::npos) << e;
  EXPECT_NE(e.find("section"), std::string::npos) << e;
}

TEST(WorldConfig, TrafficMoreActorsThanTheWorldHasLanesForIsAnErrorNamingTheKey) {
  const std::string e = error_of("world: { kind: forest, variant: short, traffic: { pickups: 10 } }\n");
  EXPECT_NE(e.find("world.traffic.pickups"), std::string::npos) << e;
  EXPECT_NE(e.find("room for only"), std::string::npos) << e;
  EXPECT_NE(e.find("(10 asked)"), std::string::npos) << e;
}

TEST(WorldConfig, TrafficALoaderTooWideForTheTunnelsIsAnErrorNamingTheKey) {
  const std::string e = error_of("world: { kind: mine, variant: short, width_m: 3, voxel_m: 0.3, wall_noise_m: 0.1, traffic: { loaders: 1 } }\n");
  EXPECT_NE(e.find("world.traffic.loaders"), std::string::npos) << e;
  EXPECT_NE(e.find("does not fit"), std::string::npos) << e;
}

TEST(WorldConfig, TrafficLaneErrorsNameTheLaneTheKeyAndWhatIsAllowed) {
  const std::string box = "world:\n  kind: box\n  length_m: 60\n  width_m: 30\n  traffic:\n    lanes:\n      - ";
  std::string e = error_of(box + "{ actor: loader, path: [[0, 10], [5, 10, 0]] }\n");
  EXPECT_NE(e.find("test.yaml:7"), std::string::npos) << e;
  EXPECT_NE(e.find("world.traffic.lanes[0].path: point 0 has 2 numbers; each point is [x, y, z]"), std::string::npos) << e;
  e = error_of(box + "{ actor: loader, path: [[0, 10, 0]] }\n");
  EXPECT_NE(e.find("world.traffic.lanes[0].path: needs at least 2 points"), std::string::npos) << e;
  e = error_of(box + "{ actor: loader, path: [[0, 10, 0], [0, 10, 0]] }\n");
  EXPECT_NE(e.find("repeats the point before it"), std::string::npos) << e;
  e = error_of(box + "{ actor: loader, path: [[0, 10, 0], [0.5, 10, 0]] }\n");
  EXPECT_NE(e.find("a lane must be at least 1 m"), std::string::npos) << e;
  e = error_of(box + "{ actor: loader, path: 3 }\n");
  EXPECT_NE(e.find("expected a list of lists of numbers"), std::string::npos) << e;
  e = error_of(box + "{ actor: loader, path: [[0, 10, .nan], [5, 10, 0]] }\n");
  EXPECT_NE(e.find("expected a list of lists of numbers"), std::string::npos) << e;
  e = error_of(box + "{ actor: truck, path: [[0, 10, 0], [5, 10, 0]] }\n");
  EXPECT_NE(e.find("world.traffic.lanes[0].actor: 'truck' is not allowed (allowed: loader, pickup, person)"), std::string::npos) << e;
  e = error_of(box + "{ path: [[0, 10, 0], [5, 10, 0]] }\n");
  EXPECT_NE(e.find("world.traffic.lanes[0].actor: missing"), std::string::npos) << e;
}

TEST(WorldConfig, TrafficCountsInAWorldWithoutLanesOfItsOwnPointAtUserLanes) {
  for (const char* kind : {"box", "carpark", "mesh"}) {
    const std::string e = error_of(std::string("world: { kind: ") + kind + ", mesh: m.ply, traffic: { pickups: 1 } }\n");
    EXPECT_NE(e.find("world.traffic.pickups: this world kind has no traffic lanes of its own"), std::string::npos) << e;
    EXPECT_NE(e.find("traffic.lanes: [{actor: pickup"), std::string::npos) << e;
  }
}

TEST(WorldConfig, TrafficAUserLaneNearerToTheRouteThanTheClearanceNamesTheLaneAndTheDistance) {
  // The box's route runs along y = 0; a pickup's footprint radius is 2.82 m, so it needs 4.62 m.
  std::string e = error_of(
      "world: { kind: box, length_m: 60, width_m: 30, traffic: { lanes: [{actor: pickup, path: [[-5, 4, 0], [5, 4, 0]]}] } }\n");
  EXPECT_NE(e.find("world.traffic.lanes[0].path: comes within 4.00 m of the route's centre line; a pickup's footprint "
                   "centre must stay 4.62 m from it (route_clearance_m = 1.8 plus half its footprint's diagonal, 2.82 m)"),
            std::string::npos)
      << e;
  e = error_of(
      "world: { kind: box, length_m: 60, width_m: 30, traffic: { route_clearance_m: 1, lanes: [{actor: pickup, path: [[-5, 4, 0], [5, 4, 0]]}] } }\n");
  EXPECT_EQ(e, "");
}

}  // namespace
}  // namespace raydar
