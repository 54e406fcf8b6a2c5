// IMU benchmarks: simulated seconds per wall second for the raw IMU with each AHRS mode, on a
// 300 s mine-like drive (counter `sim_s_per_wall_s`; docs/ARCHITECTURE.md's budget: thousands).
#include <benchmark/benchmark.h>

#include "tests/support/imu_drives.hpp"
#include "sensors/imu.hpp"
#include "sim/config.hpp"

using namespace raydar;

namespace {

const Trajectory& bench_drive() {
  static const Trajectory t = test::mine_drive(300.0);
  return t;
}

ImuConfig bench_config(const char* preset, AhrsMode mode) {
  const Config cfg = Config::from_string(std::string("imu: {preset: ") + preset + "}", "bench.yaml");
  ImuConfig c = parse_imu_config(cfg.root().section_with_preset("imu", "imu"));
  c.ahrs.mode = mode;
  return c;
}

void run(benchmark::State& st, const char* preset, AhrsMode mode) {
  const Trajectory& tr = bench_drive();
  const ImuConfig cfg = bench_config(preset, mode);
  const Iso3 T_B_S = make_iso(Quat::Identity(), Vec3(0.6, 0.2, 1.1));
  const double span_s = 60.0;
  std::vector<ImuSample> out;
  out.reserve(static_cast<std::size_t>(span_s * cfg.rate_hz) + 2);
  for (auto _ : st) {
    ImuSimulator imu(cfg, T_B_S, 1);
    out.clear();
    imu.generate_until(tr, 100.0 + span_s, out);  // the first 100 s are generated too
    benchmark::DoNotOptimize(out.data());
  }
  const double sim_s = out.back().t_meas - tr.t_begin();
  st.counters["sim_s_per_wall_s"] = benchmark::Counter(sim_s * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(out.size()) * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void BM_ImuXsensEmulatedAhrs(benchmark::State& st) { run(st, "xsens_mti30", AhrsMode::kEmulated); }
void BM_ImuXsensFilterAhrs(benchmark::State& st) { run(st, "xsens_mti30", AhrsMode::kFilter); }
void BM_ImuXsensRawOnly(benchmark::State& st) { run(st, "xsens_mti30", AhrsMode::kNone); }
void BM_ImuIdealRawOnly(benchmark::State& st) { run(st, "ideal", AhrsMode::kNone); }

}  // namespace

BENCHMARK(BM_ImuXsensEmulatedAhrs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImuXsensFilterAhrs)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImuXsensRawOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImuIdealRawOnly)->Unit(benchmark::kMillisecond);
