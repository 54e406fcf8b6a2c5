// Per-scan cost of each scan-matching method on real simulated scans: every scan of
// scenarios/mine_short.yaml (Hugin A3 in the mine, 1 401 scans, ~8 400 points per scan) and of
// scenarios/forest_short.yaml, simulated once in the fixture by the same pipeline as `raydar run`
// (world, drive, SimulatedSource), replayed through a fresh method on one core. The whole run, not its
// start: the first 20 s, with the local maps still filling, cost a scan matcher 1.2–1.7× less per
// scan than the run as a whole (docs/ODOMETRY_SCAN_MATCHING.md). One iteration is the whole replay; `s_per_scan` is its CPU time per scan (printed with an SI prefix, 3.3m = 3.3 ms) (issue #20's goal: ≤ 3.3 ms in the mine,
// ≤ 6.7 ms in the forest). Also the core pieces on one scan.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "app/simulated_source.hpp"
#include "drive/drive.hpp"
#include "odometry/covariance.hpp"
#include "odometry/factors.hpp"
#include "odometry/keyframe_odometry.hpp"
#include "odometry/kdtree.hpp"
#include "odometry/methods.hpp"
#include "odometry/preprocess.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "odometry/scan_products.hpp"

namespace raydar {
namespace {

constexpr std::size_t kPieceScan = 160;  // the scan the pieces run on: 10 s into the mine replay

struct Replay {
  std::vector<MeasurementEvent> events;  // IMU and radar in arrival order, as the suite gets them
  Calibration calib;
  std::size_t scans = 0, points = 0;
};

// The scenario's whole measurement stream (seed 1), simulated once.
const Replay& replay(const std::string& scenario) {
  static std::map<std::string, Replay> cache;
  auto it = cache.find(scenario);
  if (it != cache.end()) return it->second;
  const Scenario sc = load_scenario(std::string(RAYDAR_SOURCE_DIR) + "/scenarios/" + scenario + ".yaml", {});
  const World world = build_world(sc);
  const DriveResult dr = drive(world, sc.vehicle, sc.seed);
  SimulatedSource source(dr.truth, world, dr.mounts, sc.radar, sc.imu, sc.seed, sc.window_s);
  Replay r;
  r.calib = source.calibration();
  MeasurementEvent ev;
  while (source.next(ev)) {
    if (ev.kind == MeasurementEvent::Kind::radar) {
      ev.scan.truth.clear();  // odometry never reads it
      ++r.scans;
      r.points += ev.scan.points.size();
    }
    r.events.push_back(std::move(ev));
  }
  return cache.emplace(scenario, std::move(r)).first->second;
}

// `params`: the method's scenario keys (odometry.<id>), "{}" for the defaults.
void BM_ScanMatcher(benchmark::State& state, const std::string& scenario, const std::string& id, const std::string& params) {
  const Replay& r = replay(scenario);  // simulated in parallel, before the one-core limit
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const Config cfg = Config::from_string(params, "bench");
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<OdometryMethod> m = make_scan_matcher(id, cfg.root(), 1);
    m->set_calibration(r.calib);
    state.ResumeTiming();
    for (const MeasurementEvent& e : r.events) {
      if (e.kind == MeasurementEvent::Kind::imu)
        m->add_imu(e.imu);
      else
        benchmark::DoNotOptimize(m->add_radar(e.scan));
    }
  }
  const double scans = static_cast<double>(r.scans) * static_cast<double>(state.iterations());
  state.counters["points_per_scan"] = static_cast<double>(r.points) / static_cast<double>(r.scans);
  state.counters["scans_per_s"] = benchmark::Counter(scans, benchmark::Counter::kIsRate);
  state.counters["s_per_scan"] = benchmark::Counter(scans, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
#define RAYDAR_SCAN_MATCHER_BENCH(scenario, id)                                                                         \
  BENCHMARK_CAPTURE(BM_ScanMatcher, scenario##_##id, std::string(#scenario), std::string(#id), std::string("{}")) \
      ->Unit(benchmark::kMillisecond)                                                                            \
      ->Iterations(1)
RAYDAR_SCAN_MATCHER_BENCH(mine_short, icp);
RAYDAR_SCAN_MATCHER_BENCH(mine_short, icp_4dof);
RAYDAR_SCAN_MATCHER_BENCH(mine_short, apdgicp);
RAYDAR_SCAN_MATCHER_BENCH(mine_short, apdgicp_imu_prior);
RAYDAR_SCAN_MATCHER_BENCH(mine_short, ndt);
RAYDAR_SCAN_MATCHER_BENCH(forest_short, icp);
RAYDAR_SCAN_MATCHER_BENCH(forest_short, icp_4dof);
RAYDAR_SCAN_MATCHER_BENCH(forest_short, apdgicp);
RAYDAR_SCAN_MATCHER_BENCH(forest_short, apdgicp_imu_prior);
RAYDAR_SCAN_MATCHER_BENCH(forest_short, ndt);
#undef RAYDAR_SCAN_MATCHER_BENCH

// imu_doppler and the five scan matchers fed the mine replay together on one core, each scan to
// each method in turn as the suite feeds them, without (/0) or with (/1) one ScanProducts per scan
// (odometry/scan_products.hpp): what making the shared products once saves. `s_per_scan` is the
// six methods' CPU time per scan.
void BM_ScanMatchersTogether(benchmark::State& state) {
  const bool share = state.range(0) != 0;
  const Replay& r = replay("mine_short");
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const Config cfg = Config::from_string("{}", "bench");
  const std::vector<std::string> ids = {"imu_doppler", "icp", "icp_4dof", "apdgicp", "apdgicp_imu_prior", "ndt"};
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<std::unique_ptr<OdometryMethod>> methods;
    for (const std::string& id : ids) {
      methods.push_back(make_method(id, cfg.root().section(id), 1));
      methods.back()->set_calibration(r.calib);
    }
    state.ResumeTiming();
    for (const MeasurementEvent& e : r.events) {
      if (e.kind == MeasurementEvent::Kind::imu) {
        for (auto& m : methods) m->add_imu(e.imu);
        continue;
      }
      ScanProducts products(e.scan);
      for (auto& m : methods) {
        if (share) m->share_products(&products);
        benchmark::DoNotOptimize(m->add_radar(e.scan));
        m->share_products(nullptr);
      }
    }
  }
  const double scans = static_cast<double>(r.scans) * static_cast<double>(state.iterations());
  state.counters["s_per_scan"] = benchmark::Counter(scans, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ScanMatchersTogether)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

// A radar scan of the mine replay, for the pieces: the kPieceScan-th, or `before` scans earlier.
std::vector<Vec3> mine_scan_R(std::size_t before = 0) {
  const Replay& r = replay("mine_short");
  std::size_t k = 0;
  for (const MeasurementEvent& e : r.events)
    if (e.kind == MeasurementEvent::Kind::radar && ++k == kPieceScan - before) return radar_points_R(e.scan);
  return {};
}

// The pieces, on one scan.
void BM_RegistrationPreprocess(benchmark::State& state) {
  const std::vector<Vec3> pts = mine_scan_R();
  const PreprocessConfig cfg{.min_range_m = 2.0, .max_range_m = 42.0, .voxel_m = 0.25, .outlier_radius_m = 0.5, .outlier_min_neighbors = 1};
  for (auto _ : state) benchmark::DoNotOptimize(preprocess(pts, cfg));
}
BENCHMARK(BM_RegistrationPreprocess)->Unit(benchmark::kMillisecond);

void BM_RegistrationCovariances(benchmark::State& state) {
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<Vec3> pts = voxel_downsample(mine_scan_R(), 0.25);
  for (auto _ : state) {
    const KdTree tree(pts);
    benchmark::DoNotOptimize(estimate_plane_covariances(pts, tree, 20));
  }
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_RegistrationCovariances)->Unit(benchmark::kMillisecond);

// The k-d tree over one downsampled scan.
void BM_RegistrationTreeBuild(benchmark::State& state) {
  const std::vector<Vec3> pts = voxel_downsample(mine_scan_R(), 0.25);
  for (auto _ : state) benchmark::DoNotOptimize(KdTree(pts));
}
BENCHMARK(BM_RegistrationTreeBuild)->Unit(benchmark::kMillisecond);

// APDGICP's registration alone (association, linearisation, LM) of the middle scan against the
// scan four before it, as a keyframe, from the identity.
void BM_RegistrationGicp(benchmark::State& state) {
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const KeyframeOdometryConfig cfg;
  KdTree target_tree, source_tree;
  const PointCloud target = apdgicp_cloud(mine_scan_R(4), cfg, &target_tree);
  const PointCloud source = apdgicp_cloud(mine_scan_R(), cfg, &source_tree);
  RegistrationResult res;
  for (auto _ : state) {
    GicpFactor factor(target, target_tree, source, cfg.registration.max_correspondence_distance_m);
    benchmark::DoNotOptimize(res = register_scan(factor, Iso3::Identity(), cfg.registration));
  }
  state.counters["iterations"] = res.iterations;
  state.counters["points"] = static_cast<double>(source.size());
}
BENCHMARK(BM_RegistrationGicp)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace raydar
