// Simulated seconds per second of CPU for each vehicle preset on its default route (seed 1):
// world generation is outside the timed loop; drive() includes settling, the fixed 400 Hz Bullet
// steps with the driver, and the truth fit with its check. Counter `sim_s_per_s` is the figure.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "drive/bullet_vehicle.hpp"
#include "drive/drive.hpp"
#include "worlds/world_config.hpp"

namespace raydar {
namespace {

const World& default_world(const std::string& kind) {
  static std::map<std::string, std::unique_ptr<World>> cache;
  auto& w = cache[kind];
  if (!w) {
    const Config cfg = Config::from_string("world: {kind: " + kind + "}\n", "bench_drive");
    w = std::make_unique<World>(make_world(cfg.root().section("world"), 1));
  }
  return *w;
}

void BM_DriveDefaultRoute(benchmark::State& state, const std::string& kind, const std::string& preset) {
  const World& world = default_world(kind);
  const VehicleConfig cfg = vehicle_preset(preset);
  double simulated = 0.0, distance = 0.0;
  for (auto _ : state) {
    const DriveResult r = drive(world, cfg, 1);
    simulated += r.duration_s;
    distance = r.distance_m;
    benchmark::DoNotOptimize(r.truth.t_end());
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["route_m"] = distance;
}

// Bullet alone: one fixed 1/400 s step of the pickup on the mine mesh, rolling straight.
void BM_BulletStepMine(benchmark::State& state) {
  const World& world = default_world("mine");
  const Vec3 p0 = world.route.points.front().p_W;
  const Vec3 t0 = (world.route.points[5].p_W - p0).normalized();
  BulletVehicle car(world.mesh, vehicle_preset("pickup"), p0, t0);
  for (auto _ : state) car.step({0.0, 0.0, 0.0});
  state.counters["sim_s_per_s"] = benchmark::Counter(state.iterations() * car.dt(), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_DriveDefaultRoute, mine_pickup, std::string("mine"), std::string("pickup"))
    ->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_DriveDefaultRoute, mine_kinematic, std::string("mine"), std::string("kinematic"))
    ->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_DriveDefaultRoute, forest_wheel_loader, std::string("forest"), std::string("wheel_loader"))
    ->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_DriveDefaultRoute, carpark_trolley, std::string("carpark"), std::string("trolley"))
    ->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_BulletStepMine)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace raydar
