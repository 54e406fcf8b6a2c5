// Foundation benchmarks: trajectory queries and `eval` on 100 000 poses.
#include <benchmark/benchmark.h>

#include <cmath>

#include "odometry/metrics.hpp"
#include "sim/trajectory.hpp"

using namespace raydar;

namespace {

PoseTrajectory curvy(int n, double dt, double drift = 0.0) {
  PoseTrajectory out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) {
    const double t = i * dt;
    StampedPose p;
    p.t = t;
    p.p_W = Vec3(300 * std::sin(0.0025 * t), 200 * std::sin(0.004 * t + 0.3), 5 * std::sin(0.005 * t)) * (1 + drift);
    p.q_W_B = Quat(Eigen::AngleAxisd(0.5 * std::sin(0.01 * t) + drift * t, Vec3::UnitZ()));
    out.push_back(p);
  }
  return out;
}

void BM_TrajectoryState(benchmark::State& st) {
  const Trajectory tr = Trajectory::fit(curvy(100000, 0.01));
  double t = 0.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(tr.state(t));
    t += 0.0137;
    if (t > 999.0) t = 0.0;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_TrajectoryState);

void BM_TrajectoryFit100k(benchmark::State& st) {
  const PoseTrajectory s = curvy(100000, 0.01);
  for (auto _ : st) benchmark::DoNotOptimize(Trajectory::fit(s));
  st.SetItemsProcessed(st.iterations() * 100000);
}
BENCHMARK(BM_TrajectoryFit100k)->Unit(benchmark::kMillisecond);

void BM_Eval100kPoses(benchmark::State& st) {
  const PoseTrajectory ref = curvy(100000, 0.1);
  const PoseTrajectory est = curvy(100000, 0.1, 1e-4);
  metrics::EvalOptions opt;
  opt.align = metrics::Align::SE3;
  opt.delta = 10;
  opt.delta_unit = metrics::DeltaUnit::Meters;
  opt.pairs_from_ref = true;
  for (auto _ : st) benchmark::DoNotOptimize(metrics::evaluate(ref, est, opt));
  st.SetItemsProcessed(st.iterations() * 100000);
}
BENCHMARK(BM_Eval100kPoses)->Unit(benchmark::kMillisecond);

}  // namespace
