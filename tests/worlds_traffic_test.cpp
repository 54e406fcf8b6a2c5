// Traffic in the mine and the forest: the asked actors with their materials, moving and stopping
// for the whole run, clear of the route, inside the tunnels (never piercing a wall, the roof or a
// yard building), the same for the same seed, none by default (key errors: worlds_config_test).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim/config.hpp"
#include "tests/support/raycast.hpp"
#include "worlds/materials.hpp"
#include "worlds/mesh_builder.hpp"
#include "worlds/traffic.hpp"
#include "tests/support/world_yaml.hpp"
#include "worlds/world_config.hpp"

namespace raydar {
namespace {

using ::raydar::testing::world_from_yaml;

const char* kMine = "world: { kind: mine, variant: short, traffic: { loaders: 2, pickups: 2, persons: 3 } }\n";
const char* kForest = "world: { kind: forest, variant: short, traffic: { loaders: 1, pickups: 1, persons: 2 } }\n";

struct Site {
  World world;
  test::RayCaster caster{world.mesh};
  explicit Site(const char* yaml) : world(world_from_yaml(yaml)) {}
};

const Site& mine() {
  static const Site s(kMine);
  return s;
}
const Site& forest() {
  static const Site s(kForest);
  return s;
}

const ActorSpec& spec_of(const Actor& a) {
  for (ActorKind k : {ActorKind::Loader, ActorKind::Pickup, ActorKind::Person})
    if (a.name.rfind(actor_spec(k).name, 0) == 0) return actor_spec(k);
  ADD_FAILURE() << a.name;
  return actor_spec(ActorKind::Person);
}

double route_distance(const Vec3& q, const Route& r) {
  double best = 1e300;
  for (std::size_t j = 1; j < r.points.size(); ++j) {
    const Vec3 a = r.points[j - 1].p_W, ab = r.points[j].p_W - a;
    const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - q).norm());
  }
  return best;
}

TEST(Traffic, TheAskedActorsAreThereWithTheirOwnMaterials) {
  for (const Site* s : {&mine(), &forest()}) {
    std::multiset<std::string> kinds;
    std::set<std::uint32_t> ids;
    for (const Actor& a : s->world.actors) {
      kinds.insert(spec_of(a).name);
      ids.insert(a.object_id);
      const std::set<std::uint16_t> mats(a.mesh.material.begin(), a.mesh.material.end());
      if (spec_of(a).kind == ActorKind::Person) {
        EXPECT_EQ(mats, std::set<std::uint16_t>{mid(MaterialId::Human)}) << a.name;
      } else {
        EXPECT_EQ(mats, (std::set<std::uint16_t>{mid(MaterialId::Metal), mid(MaterialId::Glass), mid(MaterialId::Rubber)})) << a.name;
      }
      // The mesh spans the datasheet dimensions.
      Vec3 lo, hi;
      mesh_bounds(a.mesh, lo, hi);
      EXPECT_NEAR(hi.x() - lo.x(), 2 * spec_of(a).half_length_m, 1e-6) << a.name;
      EXPECT_NEAR(hi.y() - lo.y(), 2 * spec_of(a).half_width_m, 1e-6) << a.name;
      EXPECT_NEAR(hi.z() - lo.z(), spec_of(a).height_m, 1e-6) << a.name;
    }
    EXPECT_EQ(ids.size(), s->world.actors.size());
    EXPECT_EQ(*ids.begin(), 1u);
  }
  const auto& m = mine().world.actors;
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[0].name, "loader_1");
  EXPECT_EQ(m[2].name, "pickup_1");
  EXPECT_EQ(m[6].name, "person_3");
  EXPECT_EQ(forest().world.actors.size(), 4u);
}

// Every actor exists for longer than the drive can take, moves at its kind's speeds and stops.
TEST(Traffic, ActorsShuttleWithStopsForTheWholeRun) {
  for (const Site* s : {&mine(), &forest()}) {
    for (const Actor& a : s->world.actors) {
      const ActorSpec& spec = spec_of(a);
      EXPECT_EQ(a.trajectory.t_begin(), 0.0);
      EXPECT_GE(a.trajectory.t_end(), traffic_duration_s(s->world.route) - 0.1);
      double v_max = 0.0, stopped_s = 0.0;
      for (double t = 0.0; t < a.trajectory.t_end(); t += 0.05) {
        const double v = a.trajectory.state(t).v_W.norm();
        v_max = std::max(v_max, v);
        if (v < 0.01) stopped_s += 0.05;
      }
      EXPECT_GT(v_max, 0.95 * spec.speed_min_mps) << a.name;
      EXPECT_LT(v_max, 1.05 * spec.speed_max_mps) << a.name;
      EXPECT_GT(stopped_s, 2 * spec.stop_min_s) << a.name;
    }
  }
}

TEST(Traffic, NoActorComesNearerToTheRouteThanTheClearance) {
  const double clearance = TrafficParams{}.route_clearance_m;
  for (const Site* s : {&mine(), &forest()})
    for (const Actor& a : s->world.actors) {
      double closest = 1e300;
      for (double t = 0.0; t < a.trajectory.t_end(); t += 0.25)
        closest = std::min(closest, route_distance(a.trajectory.pose(t).p_W, s->world.route));
      EXPECT_GE(closest - spec_of(a).footprint_radius_m(), clearance) << a.name;
    }
}

// Rays from inside the actor's footprint, level at a third and at 90 % of its height and up from
// its roof, never meet the world within the actor: its mesh pierces no wall, roof or building.
void expect_clear_of_the_world(const Site& s) {
  for (const Actor& a : s.world.actors) {
    const ActorSpec& spec = spec_of(a);
    double worst = 1e300;
    for (double t = 0.0; t < a.trajectory.t_end(); t += 1.0) {
      const StampedPose p = a.trajectory.pose(t);
      const Mat3 R = p.q_W_B.toRotationMatrix();
      for (double hf : {0.33, 0.9}) {
        const Vec3 o = p.p_W + R.col(2) * (hf * spec.height_m);
        for (int k = 0; k < 24; ++k) {
          const double az = 2 * M_PI * k / 24;
          const Vec3 d_A(std::cos(az), std::sin(az), 0.0);
          // The footprint's boundary in this direction.
          const double inside = std::min(spec.half_length_m / std::max(std::abs(d_A.x()), 1e-9),
                                         spec.half_width_m / std::max(std::abs(d_A.y()), 1e-9));
          const auto h = s.caster.cast(o, R * d_A);
          if (h.hit) worst = std::min(worst, h.t - inside);
        }
      }
      const auto up = s.caster.cast(p.p_W + R.col(2) * 0.5, R.col(2));
      if (up.hit) worst = std::min(worst, up.t + 0.5 - spec.height_m);
    }
    EXPECT_GT(worst, 0.05) << a.name;
  }
}

TEST(Traffic, MineActorsStayInsideTheTunnels) { expect_clear_of_the_world(mine()); }
TEST(Traffic, ForestActorsMissTheYardsBuildingsAndContainers) { expect_clear_of_the_world(forest()); }

TEST(Traffic, SameSeedSameTrafficOtherSeedOtherTraffic) {
  const World again = world_from_yaml(kMine);
  EXPECT_EQ(world_hash(again), world_hash(mine().world));
  const World other = world_from_yaml(kMine, 2);
  EXPECT_NE(world_hash(other), world_hash(mine().world));
}

// The traffic has its own random stream: the static world and the route are the mine's without
// traffic, and the shipped worlds (no traffic key) have no actors.
TEST(Traffic, TrafficLeavesTheStaticWorldAndTheRouteAsTheyAre) {
  for (const auto& [plain, site] : {std::pair{"world: { kind: mine, variant: short }\n", &mine()},
                                    {"world: { kind: forest, variant: short }\n", &forest()}}) {
    World w = world_from_yaml(plain);
    EXPECT_TRUE(w.actors.empty());
    w.actors = site->world.actors;
    EXPECT_EQ(world_hash(w), world_hash(site->world));
  }
}

// Least distance from q to the polyline through `path`.
double path_distance(const Vec3& q, const std::vector<Vec3>& path) {
  Route r;
  for (const Vec3& p : path) r.points.push_back(RoutePoint{.p_W = p});
  return route_distance(q, r);
}

// `traffic.lanes`: the user says where. In a box (a world without lanes of its own) a loader on a
// straight lane and a person on an L-shaped one move along their paths, end to end, level with
// them, facing along them, for the whole run.
TEST(Traffic, AUserLaneCarriesItsActorAlongItsPathEndToEnd) {
  const std::vector<Vec3> loader_path = {{-20, 10, 0}, {20, 10, 0}};
  const std::vector<Vec3> person_path = {{-10, -6, 0}, {0, -6, 0}, {0, -12, 0}};
  const World w = world_from_yaml(
      "world:\n  kind: box\n  length_m: 60\n  width_m: 30\n  traffic:\n    lanes:\n"
      "      - { actor: loader, path: [[-20, 10, 0], [20, 10, 0]] }\n"
      "      - { actor: person, path: [[-10, -6, 0], [0, -6, 0], [0, -12, 0]] }\n");
  ASSERT_EQ(w.actors.size(), 2u);
  EXPECT_EQ(w.actors[0].name, "loader_1");
  EXPECT_EQ(w.actors[1].name, "person_1");
  EXPECT_EQ(w.actors[0].object_id, 1u);
  EXPECT_EQ(w.actors[1].object_id, 2u);
  for (const auto& [a, path] : {std::pair{&w.actors[0], &loader_path}, {&w.actors[1], &person_path}}) {
    EXPECT_GE(a->trajectory.t_end(), traffic_duration_s(w.route) - 0.1);
    double off_path = 0.0, to_front = 1e300, to_back = 1e300, misaligned = 0.0;
    for (double t = 0.0; t < a->trajectory.t_end(); t += 0.05) {
      const TrajectoryState x = a->trajectory.state(t);
      off_path = std::max(off_path, path_distance(x.p_W, *path));
      to_front = std::min(to_front, (x.p_W - path->front()).norm());
      to_back = std::min(to_back, (x.p_W - path->back()).norm());
      EXPECT_NEAR(x.p_W.z(), 0.0, 1e-6) << a->name << " at t = " << t;
      // Moving and not turning at an inner point: the body x axis is along the velocity, or against it.
      bool at_corner = false;
      for (std::size_t k = 1; k + 1 < path->size(); ++k) at_corner |= (x.p_W - (*path)[k]).norm() < 0.5;
      if (x.v_W.norm() > 0.3 && !at_corner) {
        const Vec3 fwd = x.q_W_B.toRotationMatrix().col(0);
        misaligned = std::max(misaligned, fwd.cross(x.v_W.normalized()).norm());
      }
    }
    EXPECT_LT(off_path, 0.05) << a->name;
    EXPECT_LT(to_front, 0.01) << a->name;
    EXPECT_LT(to_back, 0.01) << a->name;
    EXPECT_LT(misaligned, 0.05) << a->name;
  }
}

// The user's lanes come after the world's own traffic and leave it as it was: the mine's person_1
// is the same with or without a user lane, and the lane's actor is person_2.
TEST(Traffic, UserLanesLeaveTheWorldsOwnTrafficAsItWas) {
  const World own = world_from_yaml("world: { kind: mine, variant: short, traffic: { persons: 1 } }\n");
  ASSERT_EQ(own.actors.size(), 1u);
  // A lane between the two ends of person_1's walkway: clear of the route by construction.
  const auto at = [&](double t) { return own.actors[0].trajectory.pose(t).p_W; };
  Vec3 a = at(0.0), b = a;
  for (double t = 0.0; t < own.actors[0].trajectory.t_end(); t += 0.5)
    if ((at(t) - a).norm() > (b - a).norm()) b = at(t);
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "world: { kind: mine, variant: short, traffic: { persons: 1, lanes: [{actor: person, path: "
                "[[%.6f, %.6f, %.6f], [%.6f, %.6f, %.6f]]}] } }\n",
                a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  const World both = world_from_yaml(yaml);
  ASSERT_EQ(both.actors.size(), 2u);
  EXPECT_EQ(both.actors[1].name, "person_2");
  for (double t = 0.0; t < own.actors[0].trajectory.t_end(); t += 0.1)
    ASSERT_EQ(both.actors[0].trajectory.pose(t).p_W, own.actors[0].trajectory.pose(t).p_W) << t;
  World static_part = both;
  static_part.actors.clear();
  World plain = world_from_yaml("world: { kind: mine, variant: short }\n");
  EXPECT_EQ(world_hash(static_part), world_hash(plain));
  EXPECT_LT(path_distance(both.actors[1].trajectory.pose(30.0).p_W, {a, b}), 0.01);
}

// A world without a route (a mesh world driven by a replayed trajectory) gives its actors an hour.
TEST(Traffic, WithoutARouteActorsMoveForAnHour) { EXPECT_EQ(traffic_duration_s(Route{}), kTrafficWithoutRouteS); }

}  // namespace
}  // namespace raydar
