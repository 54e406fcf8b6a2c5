// Generation time and size of the default worlds (issue budget: default mine ≤ 10 s on one core).
#include <benchmark/benchmark.h>

#include "worlds/carpark.hpp"
#include "worlds/forest.hpp"
#include "worlds/mine.hpp"

namespace raydar {
namespace {

template <class Make>
void report(benchmark::State& state, Make make) {
  std::size_t tris = 0, verts = 0;
  double route = 0.0;
  for (auto _ : state) {
    const World w = make();
    tris = w.mesh.triangle_count();
    verts = w.mesh.vertex_count();
    route = w.route.length_m();
    benchmark::DoNotOptimize(w.mesh.vertices.data());
  }
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["vertices"] = static_cast<double>(verts);
  state.counters["route_m"] = route;
  state.counters["mesh_MB"] = static_cast<double>(verts * 12 + tris * 14) / 1e6;
}

void BM_WorldMineDefault(benchmark::State& s) { report(s, [] { return make_mine(MineParams{}, 1); }); }
void BM_WorldMineShort(benchmark::State& s) { report(s, [] { return make_mine(MineParams::short_variant(), 1); }); }
void BM_WorldForestDefault(benchmark::State& s) { report(s, [] { return make_forest(ForestParams{}, 1); }); }
void BM_WorldCarparkDefault(benchmark::State& s) { report(s, [] { return make_carpark(CarparkParams{}, 1); }); }

BENCHMARK(BM_WorldMineDefault)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_WorldMineShort)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_WorldForestDefault)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_WorldCarparkDefault)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace raydar
