// Radar speed (budgets: docs/ARCHITECTURE.md): a hugin_a3 scan in the default mine world on one core, raw
// Embree on exactly the same primary rays, their ratio, and scans in parallel over TBB. Argument 0
// of the scan benchmarks: the earlier incoherent model (scenarios/examples/mine_short_incoherent.yaml);
// 1: the preset's coherent model (docs/RADAR.md §3–§4). BM_RadarScan_MineTriangles:
// the coherent scan's cost over mine worlds of different triangle counts. BM_ScanRealism_HuginMine:
// the per-scan realism diagnostic of `raydar run` on consecutive Hugin scans.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <ctime>
#include <memory>

#include "tests/support/radar_worlds.hpp"
#include "sensors/embree_scene.hpp"
#include "sensors/radar.hpp"
#include "sensors/radar_config.hpp"
#include "sensors/scan_realism.hpp"
#include "sim/rng.hpp"
#include "worlds/mine.hpp"

using namespace raydar;
using namespace raydar::radar_test;

namespace {

// CPU seconds of the calling thread: the in-loop splits below stay meaningful on a loaded machine,
// where wall-clock splits also count the time other processes hold the core.
double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

alignas(32) const int kAllValid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};

struct MineBench {
  World world;
  Trajectory traj;
  Iso3 T_B_R = mount(Vec3(1.0, 0.0, 0.3));
  std::unique_ptr<RadarModel> radar, coherent;  // radar: the incoherent model (only with_preset); coherent: the preset
  std::unique_ptr<EmbreeScene> raw;  // a separate scene for the raw baseline
  double duration_s;

  explicit MineBench(const MineParams& params = MineParams{}, double duration = 120.0, bool with_preset = true)
      : world(make_mine(params, 1)), duration_s(duration) {
    traj = route_trajectory(world.route, 7.8, 1.7, duration_s);
    const RadarConfig cfg = radar_preset("hugin_a3");
    if (with_preset) radar = std::make_unique<RadarModel>(incoherent_model(cfg), world, T_B_R);
    coherent = std::make_unique<RadarModel>(cfg, world, T_B_R, 1);
    raw = std::make_unique<EmbreeScene>(world, cfg.embree_isa);
  }
  const RadarModel& model(std::int64_t arg) const { return arg == 1 ? *coherent : *radar; }
  double t_of(std::size_t k) const { return 1.0 + std::fmod(k * 0.37, duration_s - 2.0); }

  // The scan's primary rays at time t, in the model's packet layout (one cell's sub-rays per packet).
  std::vector<RTCRayHit8> packets(double t) const {
    const Iso3 T = traj.state(t).T_W_B() * T_B_R;
    const auto& dirs = coherent->subray_directions_R();
    const int n_sub = coherent->config().subrays_per_cell();
    std::vector<RTCRayHit8> out;
    for (std::size_t c0 = 0; c0 < dirs.size(); c0 += static_cast<std::size_t>(n_sub))
      for (int s0 = 0; s0 < n_sub; s0 += 8) {
        RTCRayHit8 rh{};
        for (int j = 0; j < 8; ++j) {
          const int s = std::min(s0 + j, n_sub - 1);
          const Vec3 d = T.linear() * dirs[c0 + static_cast<std::size_t>(s)].cast<double>();
          rh.ray.org_x[j] = static_cast<float>(T.translation().x());
          rh.ray.org_y[j] = static_cast<float>(T.translation().y());
          rh.ray.org_z[j] = static_cast<float>(T.translation().z());
          rh.ray.dir_x[j] = static_cast<float>(d.x());
          rh.ray.dir_y[j] = static_cast<float>(d.y());
          rh.ray.dir_z[j] = static_cast<float>(d.z());
          rh.ray.tnear[j] = 0.0f;
          rh.ray.tfar[j] = static_cast<float>(coherent->config().max_range_m);
          rh.ray.mask[j] = 0xFFFFFFFFu;
          rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
        }
        out.push_back(rh);
      }
    return out;
  }
  void cast_raw(std::vector<RTCRayHit8>& p, const int* valid) const {
    for (RTCRayHit8& rh : p) raw->intersect8_static(valid, rh, true);
  }
  // Thread CPU seconds of raw Embree on the scan's primary rays at time t (packets built untimed).
  double raw_cast_cpu_s(double t) const {
    std::vector<RTCRayHit8> p = packets(t);
    const double t0 = thread_cpu_s();
    {
      ScopedFlushDenormals ftz;
      cast_raw(p, kAllValid);
    }
    return thread_cpu_s() - t0;
  }
};

MineBench& bench() {
  static MineBench b;
  return b;
}


void BM_RadarScan_HuginMine(benchmark::State& state) {
  MineBench& b = bench();
  const RadarModel& radar = b.model(state.range(0));
  std::size_t k = 0, points = 0, rays = 0;
  for (auto _ : state) {
    Rng rng = Rng::stream(1, "radar").child(k);
    RadarScanStats st;
    const RadarScan scan = radar.simulate_scan(b.traj, static_cast<std::uint32_t>(k), b.t_of(k), rng, &st);
    points += scan.points.size();
    rays += st.rays;
    ++k;
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.counters["points_per_scan"] = static_cast<double>(points) / k;
  state.counters["rays_per_scan"] = static_cast<double>(rays) / k;
  state.counters["triangles"] = static_cast<double>(b.raw->static_triangle_count());
}
BENCHMARK(BM_RadarScan_HuginMine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RawEmbree_HuginRays(benchmark::State& state) {
  MineBench& b = bench();
  std::vector<std::vector<RTCRayHit8>> sets;
  for (std::size_t k = 0; k < 16; ++k) sets.push_back(b.packets(b.t_of(k)));
  std::size_t k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<RTCRayHit8> p = sets[k % sets.size()];  // fresh tfar and geomID
    state.ResumeTiming();
    ScopedFlushDenormals ftz;
    b.cast_raw(p, kAllValid);
    benchmark::DoNotOptimize(p.data());
    ++k;
  }
  state.counters["rays_per_scan"] = 8.0 * sets[0].size();
}
BENCHMARK(BM_RawEmbree_HuginRays)->Unit(benchmark::kMillisecond);

// All three on the same poses in one loop: raw Embree on the scan's primary rays, the model's ray
// stage alone (RadarModel::trace_rays: the same primary rays plus ghost bounces, with the hit
// records) and the whole scan, each in thread CPU time. ray_stage_over_raw is the model's ray cost
// against raw Embree (budget: within 2×); scan_over_raw adds power, detection, refinement and noise.
void BM_RadarScan_OverRawEmbree(benchmark::State& state) {
  MineBench& b = bench();
  const RadarModel& radar = b.model(state.range(0));
  double scan_s = 0.0, raw_s = 0.0, ray_s = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    raw_s += b.raw_cast_cpu_s(b.t_of(k));
    Rng rng = Rng::stream(1, "radar").child(k);
    const double t1 = thread_cpu_s();
    benchmark::DoNotOptimize(radar.trace_rays(b.traj, b.t_of(k)));
    const double t2 = thread_cpu_s();
    const RadarScan scan = radar.simulate_scan(b.traj, static_cast<std::uint32_t>(k), b.t_of(k), rng);
    const double t3 = thread_cpu_s();
    benchmark::DoNotOptimize(scan.points.data());
    ray_s += t2 - t1;
    scan_s += t3 - t2;
    ++k;
  }
  state.counters["scan_ms"] = 1e3 * scan_s / k;
  state.counters["ray_stage_ms"] = 1e3 * ray_s / k;
  state.counters["raw_embree_ms"] = 1e3 * raw_s / k;
  state.counters["ray_stage_over_raw"] = ray_s / raw_s;
  state.counters["scan_over_raw"] = scan_s / raw_s;
}
BENCHMARK(BM_RadarScan_OverRawEmbree)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The per-scan cost against the world's triangle count (coherent model). Arguments: the short mine
// (MineParams::short_variant(), a 400 m route) with its surface lattice at 450, 300 and 200 mm —
// the same tunnels in ~0.45×, 1× and ~2.3× the triangles — and the default mine (MineParams{},
// 300 mm, the 4.5 km plan). raw_embree_ms: raw Embree on the same primary rays, as in
// BM_RadarScan_OverRawEmbree. One world is kept at a time.
const MineBench& sized_mine(std::int64_t arg) {
  static std::int64_t built = -1;
  static std::unique_ptr<MineBench> b;
  if (arg != built) {
    b.reset();
    MineParams p = arg == 3 ? MineParams{} : MineParams::short_variant();
    if (arg == 0) p.voxel_m = 0.45;
    if (arg == 2) p.voxel_m = 0.2;
    b = std::make_unique<MineBench>(p, arg == 3 ? 120.0 : 45.0, false);
    built = arg;
  }
  return *b;
}

void BM_RadarScan_MineTriangles(benchmark::State& state) {
  const MineBench& b = sized_mine(state.range(0));
  double raw_s = 0.0, scan_cpu_s = 0.0;
  std::size_t k = 0, points = 0;
  for (auto _ : state) {
    raw_s += b.raw_cast_cpu_s(b.t_of(k));
    Rng rng = Rng::stream(1, "radar").child(k);
    const double t1 = thread_cpu_s();
    const RadarScan scan = b.coherent->simulate_scan(b.traj, static_cast<std::uint32_t>(k), b.t_of(k), rng);
    const double t2 = thread_cpu_s();
    benchmark::DoNotOptimize(scan.points.data());
    scan_cpu_s += t2 - t1;
    points += scan.points.size();
    ++k;
  }
  state.counters["triangles"] = static_cast<double>(b.raw->static_triangle_count());
  state.counters["scan_ms"] = 1e3 * scan_cpu_s / k;
  state.counters["raw_embree_ms"] = 1e3 * raw_s / k;
  state.counters["scan_over_raw"] = scan_cpu_s / raw_s;
  state.counters["points_per_scan"] = static_cast<double>(points) / k;
}
BENCHMARK(BM_RadarScan_MineTriangles)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// The scan-realism diagnostic `raydar run` computes for every scan (sensors/scan_realism.hpp): a
// Hugin scan against the scan before, both of the preset's coherent model, 16 such pairs in turn.
void BM_ScanRealism_HuginMine(benchmark::State& state) {
  MineBench& b = bench();
  struct Pair {
    std::vector<Vec3> prev, curr;
    Iso3 T_prev_curr;
  };
  std::vector<Pair> pairs;
  const double dt = 1.0 / b.coherent->config().rate_hz;
  const auto cloud = [&](double t, std::uint32_t seq) {
    Rng rng = Rng::stream(1, "radar").child(seq);
    std::vector<Vec3> p;
    for (const RadarPoint& q : b.coherent->simulate_scan(b.traj, seq, t, rng).points) p.emplace_back(q.x, q.y, q.z);
    return p;
  };
  for (std::uint32_t k = 0; k < 16; ++k) {
    const double t = b.t_of(k);
    const Iso3 T_W_prev = b.traj.state(t).T_W_B() * b.T_B_R, T_W_curr = b.traj.state(t + dt).T_W_B() * b.T_B_R;
    pairs.push_back({cloud(t, 2 * k), cloud(t + dt, 2 * k + 1), T_W_prev.inverse() * T_W_curr});
  }
  std::size_t k = 0, points = 0;
  for (auto _ : state) {
    const Pair& p = pairs[k++ % pairs.size()];
    benchmark::DoNotOptimize(scan_realism(p.prev, p.curr, p.T_prev_curr));
    points += p.curr.size();
  }
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(k);
}
BENCHMARK(BM_ScanRealism_HuginMine)->Unit(benchmark::kMillisecond);

// 32 scans through tbb::parallel_for with 1 or 2 threads: scans per second should double.
void BM_RadarScans_Parallel(benchmark::State& state) {
  MineBench& b = bench();
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  const std::size_t n = 32;
  std::vector<std::size_t> sizes(n);
  for (auto _ : state) {
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t k) {
      Rng rng = Rng::stream(1, "radar").child(k);
      sizes[k] = b.radar->simulate_scan(b.traj, static_cast<std::uint32_t>(k), b.t_of(k), rng).points.size();
    });
    benchmark::DoNotOptimize(sizes.data());
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RadarScans_Parallel)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
