// Per-scan cost of each scan-matching method on Hugin-sized scans (~10 000 points, 80° × 30°,
// 42 m) of a synthetic tunnel drive at the mine's 5.8 m/s and the Hugin's 16 Hz, on one core
// (budget, docs/ARCHITECTURE.md: ≥ 80 Hz, i.e. ≤ 12.5 ms per scan). Also the core pieces on one scan.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <memory>

#include "tests/support/scan_synthetic.hpp"
#include "odometry/covariance.hpp"
#include "odometry/kdtree.hpp"
#include "odometry/preprocess.hpp"
#include "odometry/scan_matching_methods.hpp"

namespace raydar {
namespace {

struct Drive {
  std::vector<std::vector<ImuSample>> imu;  // samples before each scan
  std::vector<RadarScan> scans;
  Calibration calib;
};

const Drive& hugin_drive() {
  static const Drive d = [] {
    Drive out;
    const double speed = 5.8, rate = 16.0, duration = 4.0;
    const Trajectory traj = synth::tunnel_drive(duration + 0.5, speed);
    const synth::Scene scene = synth::Scene::tunnel(speed * duration + 45.0);
    out.calib.T_B_radar = make_iso(Quat::Identity(), Vec3(1.2, 0.0, 0.6));
    synth::SensorModel m;
    m.rays = 11000;  // ~10 000 hits in range
    m.range_sigma_m = 0.05;
    Rng rng = Rng::stream(1, "bench.registration");
    double t_imu = 0.0;
    std::uint32_t seq = 0;
    for (double t = 0.1; t <= duration; t += 1.0 / rate, ++seq) {
      std::vector<ImuSample> batch;
      for (; t_imu <= t; t_imu += 1.0 / 400.0) batch.push_back(synth::ideal_imu(traj, t_imu));
      const TrajectoryState s = traj.state(t);
      out.imu.push_back(std::move(batch));
      out.scans.push_back(synth::radar_scan(scene, s.T_W_B() * out.calib.T_B_radar, synth::radar_velocity_R(s, out.calib.T_B_radar), t, seq, m, rng));
    }
    return out;
  }();
  return d;
}

// `params`: the method's scenario keys (odometry.<id>), "{}" for the defaults.
void BM_ScanMatcher(benchmark::State& state, const std::string& id, const std::string& params) {
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const Drive& d = hugin_drive();
  const Config cfg = Config::from_string(params, "bench");
  std::unique_ptr<OdometryMethod> m;
  std::size_t k = 0, points = 0;
  for (auto _ : state) {
    if (!m || k == d.scans.size()) {
      state.PauseTiming();
      m = make_scan_matcher(id, cfg.root(), 1);
      m->set_calibration(d.calib);
      k = 0;
      state.ResumeTiming();
    }
    for (const ImuSample& s : d.imu[k]) m->add_imu(s);
    benchmark::DoNotOptimize(m->add_radar(d.scans[k]));
    points += d.scans[k].points.size();
    ++k;
  }
  state.counters["points_per_scan"] = static_cast<double>(points) / static_cast<double>(state.iterations());
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_ScanMatcher, icp, std::string("icp"), std::string("{}"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanMatcher, icp_4dof, std::string("icp_4dof"), std::string("{}"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanMatcher, apdgicp, std::string("apdgicp"), std::string("{}"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanMatcher, apdgicp_imu_prior, std::string("apdgicp_imu_prior"), std::string("{}"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ScanMatcher, ndt, std::string("ndt"), std::string("{}"))->Unit(benchmark::kMillisecond);
// The radar covariance added to the PLANE disc instead of scaling it (the fusion before the
// ideal-car-park fix), for an A/B figure on the same machine load.
BENCHMARK_CAPTURE(BM_ScanMatcher, apdgicp_additive, std::string("apdgicp"), std::string("{radar_covariance_fusion: additive}"))
    ->Unit(benchmark::kMillisecond);

// The pieces, on one scan.
void BM_RegistrationPreprocess(benchmark::State& state) {
  const std::vector<Vec3> pts = radar_points_R(hugin_drive().scans[10]);
  const PreprocessConfig cfg{.min_range_m = 2.0, .max_range_m = 42.0, .voxel_m = 0.25, .outlier_radius_m = 0.5, .outlier_min_neighbors = 1};
  for (auto _ : state) benchmark::DoNotOptimize(preprocess(pts, cfg));
}
BENCHMARK(BM_RegistrationPreprocess)->Unit(benchmark::kMillisecond);

void BM_RegistrationCovariances(benchmark::State& state) {
  tbb::global_control one_core(tbb::global_control::max_allowed_parallelism, 1);
  const std::vector<Vec3> pts = voxel_downsample(radar_points_R(hugin_drive().scans[10]), 0.25);
  for (auto _ : state) {
    const KdTree tree(pts);
    benchmark::DoNotOptimize(estimate_plane_covariances(pts, tree, 20));
  }
  state.counters["points"] = static_cast<double>(pts.size());
}
BENCHMARK(BM_RegistrationCovariances)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace raydar
