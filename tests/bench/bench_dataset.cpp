// Dataset export and read-back on Hugin-sized scans (10 000 points): the per-scan cost of the PLY
// file, the PointCloud2 codec, and a whole dataset (files + bag) written and read through
// MeasurementSource. At 16 Hz the export has 62 ms per scan; it should take a small part of that.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <unistd.h>

#include "recording/dataset_reader.hpp"
#include "recording/dataset_writer.hpp"
#include "recording/field_profiles.hpp"
#include "recording/ply_cloud.hpp"
#include "sim/error.hpp"
#include "sim/rng.hpp"

namespace raydar {
namespace {

RadarScan hugin_scan(std::uint32_t seq, bool with_truth) {
  Rng rng = Rng::stream(3, "bench_dataset").child(seq);
  RadarScan s;
  s.seq = seq;
  s.t_meas = s.stamp = 0.0625 * seq;
  s.arrival = s.t_meas + 0.1;
  s.points.resize(10000);
  for (auto& p : s.points) {
    p.x = static_cast<float>(rng.uniform(1, 40));
    p.y = static_cast<float>(rng.uniform(-20, 20));
    p.z = static_cast<float>(rng.uniform(-5, 5));
    p.doppler = static_cast<float>(rng.normal());
    p.snr_db = static_cast<float>(rng.uniform(5, 40));
    p.power = p.snr_db - 80.0f;
    p.range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    p.azimuth = std::atan2(p.y, p.x);
    p.elevation = std::atan2(p.z, std::hypot(p.x, p.y));
  }
  if (with_truth) s.truth.resize(s.points.size());
  return s;
}

std::filesystem::path bench_dir(const char* name) {
  return std::filesystem::temp_directory_path() / (std::string("raydar_bench_") + name + "_" + std::to_string(::getpid()));
}

void BM_PlyWriteRead10k(benchmark::State& state) {
  const RadarScan scan = hugin_scan(0, true);
  const auto dir = bench_dir("ply");
  std::filesystem::create_directories(dir);
  RadarScan back;
  for (auto _ : state) {
    write_radar_ply(dir / "scan.ply", scan);
    read_radar_ply(dir / "scan.ply", back);
    benchmark::DoNotOptimize(back.points.data());
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_PlyWriteRead10k)->Unit(benchmark::kMillisecond);

void BM_CloudEncodeDecode10k(benchmark::State& state) {
  const RadarScan scan = hugin_scan(0, false);
  const FieldProfile& profile = field_profile(state.range(0) == 0 ? "raydar" : "hugin");
  std::vector<std::uint8_t> bytes(scan.points.size() * point_step(profile));
  CloudLayout layout;
  for (std::size_t i = 0; i < profile.fields.size(); ++i)
    layout.fields.push_back({profile.fields[i].name, static_cast<std::uint32_t>(4 * i), 7});
  layout.point_step = point_step(profile);
  layout.width = static_cast<std::uint32_t>(scan.points.size());
  layout.row_step = layout.point_step * layout.width;
  const CloudDecoder decoder(profile, layout, "bench");
  std::vector<RadarPoint> back;
  for (auto _ : state) {
    encode_points(profile, scan.points, bytes);
    decoder.decode(layout, bytes, back);
    benchmark::DoNotOptimize(back.data());
  }
  state.SetLabel(profile.name);
  state.SetItemsProcessed(state.iterations() * 10000);
}
BENCHMARK(BM_CloudEncodeDecode10k)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// 32 scans of 10 000 points + 2 s of 400 Hz IMU: written as files + bag, then read from the bag.
void BM_DatasetWriteAndReadBag(benchmark::State& state) {
  std::vector<RadarScan> scans;
  for (std::uint32_t k = 0; k < 32; ++k) scans.push_back(hugin_scan(k, true));
  const auto dir = bench_dir("dataset");
  for (auto _ : state) {
    std::filesystem::remove_all(dir);
    try {
      DatasetWriter w(dir, DatasetOptions{}, Calibration{});
      std::size_t k = 0;
      for (int i = 0; i < 800; ++i) {
        ImuSample m;
        m.t_meas = m.stamp = 0.0025 * i;
        m.arrival = m.t_meas + 0.002;
        while (k < scans.size() && scans[k].t_meas <= m.t_meas) w.add_scan(scans[k++]);
        w.add_imu(m);
      }
      w.finish();
      auto src = MeasurementSource::open(dir / "dataset.bag");
      MeasurementEvent ev;
      std::size_t points = 0;
      while (src->next(ev))
        if (ev.kind == MeasurementEvent::Kind::radar) points += ev.scan.points.size();
      benchmark::DoNotOptimize(points);
    } catch (const DataError& e) {
      state.SkipWithError(e.what());
      break;
    }
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * 32);  // scans
}
BENCHMARK(BM_DatasetWriteAndReadBag)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace raydar
