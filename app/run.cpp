#include "app/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/metrics_json.hpp"
#include "app/external_run.hpp"
#include "app/files.hpp"
#include "app/interrupt.hpp"
#include "app/report/report.hpp"
#include "app/scan_diagnostics.hpp"
#include "app/scenario.hpp"
#include "app/simulated_source.hpp"
#include "app/suite.hpp"
#include "drive/drive.hpp"
#include "recording/dataset_writer.hpp"
#include "sim/error.hpp"
#include "sim/tum.hpp"
#include "worlds/world_config.hpp"

namespace fs = std::filesystem;

namespace raydar {

// ---------------------------------------------------------------------------------------------
void write_report_staged(const fs::path& staged, const fs::path& out, bool plots) {
  auto renamed = [&](std::string msg) {
    const std::string from = staged.string(), to = out.string();
    for (std::size_t i = msg.find(from); i != std::string::npos; i = msg.find(from, i + to.size())) msg.replace(i, from.size(), to);
    return msg;
  };
  try {
    report::write_report(staged, plots);
  } catch (const UsageError& e) {
    throw UsageError(renamed(e.what()));
  } catch (const DataError& e) {
    throw DataError(renamed(e.what()));
  }
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A progress line on stderr (a terminal only), refreshed once per `every_s` of stream time.
class Progress {
 public:
  Progress(bool enabled, const Trajectory& truth, std::size_t total_scans, double total_m, double every_s)
      : on_(enabled && ::isatty(2)), truth_(truth), total_(total_scans), total_m_(total_m), every_s_(every_s),
        t0_(Clock::now()) {}
  void update(std::size_t scans, double t) {
    if (!on_ || t < next_t_) return;
    next_t_ = t + every_s_;
    const double dist_m = truth_distance_at(truth_, {t}).front();
    const double el = seconds_since(t0_);
    const double rate = el > 0 ? double(scans) / el : 0.0;
    const double eta = rate > 0 ? double(total_ - std::min(scans, total_)) / rate : 0.0;
    std::fprintf(stderr, "\r  scans %zu/%zu  %.2f/%.2f km  %.0f scans/s  ETA %d:%02d   ", scans, total_, dist_m / 1000.0,
                 total_m_ / 1000.0, rate, int(eta) / 60, int(eta) % 60);
  }
  void done() {
    if (on_) std::fprintf(stderr, "\n");
  }

 private:
  bool on_;
  const Trajectory& truth_;
  std::size_t total_;
  double total_m_, every_s_, next_t_ = -1e300;
  Clock::time_point t0_;
};

// What a run keeps of the stream besides the suite's estimates: the dataset (when exported), with
// the truth states interleaved in time because its bag is written in record order, and one
// diagnostics row per scan.
class StreamRecorder {
 public:
  StreamRecorder(const Trajectory& truth, double truth_rate_hz, std::unique_ptr<DatasetWriter> dataset,
                 ExternalInputs& external, Progress& progress, ScanDiagnostics* diagnostics)
      : truth_(truth), truth_dt_(1.0 / truth_rate_hz), dataset_(std::move(dataset)), external_(external),
        progress_(progress), diagnostics_(diagnostics) {}

  void add(const MeasurementEvent& e) {
    check_interrupt();  // beside the suite's parallel batches (stream_to_suite); it ends the stream
    external_.add(e);
    add_truth_until(e.arrival());
    if (e.kind == MeasurementEvent::Kind::imu) {
      if (dataset_) dataset_->add_imu(e.imu);
      return;
    }
    if (dataset_) dataset_->add_scan(e.scan);
    if (diagnostics_) diagnostics_->add(e.scan);
    progress_.update(++scans_, e.scan.t_meas);
  }
  // The truth after the last event; closes the dataset.
  void finish() {
    add_truth_until(truth_.t_end());
    progress_.done();
    if (dataset_) dataset_->finish();
    external_.finish();
  }

 private:
  void add_truth_until(double t_limit) {
    if (!dataset_) return;
    for (; truth_.t_begin() + double(next_truth_) * truth_dt_ <= std::min(t_limit, truth_.t_end()) + 1e-9; ++next_truth_)
      dataset_->add_truth(truth_.state(std::min(truth_.t_end(), truth_.t_begin() + double(next_truth_) * truth_dt_)));
  }

  const Trajectory& truth_;
  double truth_dt_;
  std::unique_ptr<DatasetWriter> dataset_;
  ExternalInputs& external_;
  Progress& progress_;
  ScanDiagnostics* diagnostics_;  // none for `raydar simulate`, which writes no diagnostics
  std::size_t next_truth_ = 0, scans_ = 0;
};

// The dataset export of `raydar simulate` (always; into OUT itself) or of `raydar run` (when the
// scenario's export is on; into OUT/dataset), else none.
std::unique_ptr<DatasetWriter> open_dataset(const RunRequest& req, const Scenario& sc, const Calibration& mounts,
                                            const fs::path& out) {
  if (req.stage != RunStage::Simulate && !sc.export_enabled) return nullptr;
  DatasetOptions opt = sc.dataset;
  if (req.stage == RunStage::Simulate && !opt.files && !opt.bag) opt.files = opt.bag = true;
  const fs::path dir = req.stage == RunStage::Simulate ? out : out / "dataset";
  fs::create_directories(dir);
  return std::make_unique<DatasetWriter>(dir, opt, mounts, sc.config.resolved_yaml());
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw DataError(p.string() + ": write failed");
}

void write_map_xy(const World& world, const fs::path& path) {
  // Top-down map background: mesh vertices thinned to one per 0.5 m cell.
  std::map<std::pair<long, long>, std::pair<float, float>> cells;
  const auto& v = world.mesh.vertices;
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
    const auto key = std::make_pair(std::lround(v[i] * 2.0), std::lround(v[i + 1] * 2.0));
    cells.emplace(key, std::make_pair(v[i], v[i + 1]));
  }
  std::ofstream out(path);
  out << "x,y\n";
  char buf[64];
  for (const auto& [k, xy] : cells) {
    std::snprintf(buf, sizeof buf, "%.2f,%.2f\n", xy.first, xy.second);
    out << buf;
  }
}

}  // namespace

void validate_scenario(const std::string& scenario_path, const std::vector<std::string>& overrides, bool with_world) {
  const Scenario sc = load_scenario(scenario_path, overrides);
  if (with_world) build_world(sc);
}

void run_scenario(const RunRequest& req) {
  const InterruptScope interrupts;  // SIGINT/SIGTERM: checked below; StagingDir removes the staging folder
  const auto t_start = Clock::now();
  Scenario sc = load_scenario(req.scenario_path, req.overrides);
  const bool run = req.stage == RunStage::Run;
  OdometrySuite suite(run ? sc.methods : std::vector<std::string>{}, sc.odometry, sc.seed,
                      run ? req.user_methods : std::vector<UserMethod>{});
  StagingDir staging(req.out, req.force);
  const fs::path out = staging.path();

  // --- world and drive: the one truth.
  const auto t_world = Clock::now();
  const World world = build_world(sc);
  check_interrupt();
  const double world_s = seconds_since(t_world);
  write_text(out / "scenario.resolved.yaml", sc.config.resolved_yaml());
  const auto t_drive = Clock::now();
  const DriveResult dr = drive_scenario(sc, world);
  const Trajectory& truth = dr.truth;
  const double drive_s = seconds_since(t_drive);
  check_interrupt();
  write_tum((out / "truth.tum").string(), truth.sample(1.0 / sc.truth_rate_hz));

  // --- the measurement stream, into the suite and the recorder.
  SimulatedSource source(truth, world, dr.mounts, sc.radar, sc.imu, sc.seed, sc.window_s);
  suite.set_calibration(source.calibration());
  Progress progress(req.progress, truth, source.scan_count(), dr.distance_m, sc.window_s);
  ScanDiagnostics diags(truth, dr.mounts.T_B_radar, source.scan_count());
  const std::vector<ExternalMethod> external = req.stage == RunStage::Run ? sc.external : std::vector<ExternalMethod>{};
  ExternalInputs external_inputs(external, out, source.calibration());
  StreamRecorder recorder(truth, sc.truth_rate_hz, open_dataset(req, sc, dr.mounts, out), external_inputs, progress,
                          req.stage == RunStage::Simulate ? nullptr : &diags);
  const std::size_t scans = stream_to_suite(source, suite, [&](const MeasurementEvent& e) { recorder.add(e); });
  recorder.finish();
  if (req.stage == RunStage::Simulate) {
    staging.commit();
    return;
  }

  // --- the external methods on the recorded stream; then every method is scored.
  const std::vector<ExternalResult> ext = run_external_methods(external, external_inputs, out, req.out, sc.seed);
  external_inputs.remove();
  for (const ExternalResult& r : ext) suite.add_external(r.id, r.estimates, r.wall_s, scans, r.status, r.error);

  // --- evaluate, then the report from the output folder alone.
  fs::create_directories(out / "estimates");
  fs::create_directories(out / "diagnostics");
  suite.write_estimates(out / "estimates");
  RunMetrics metrics{sc.name, sc.seed, path_length(dr.steps), truth.t_end() - truth.t_begin(), scans, {}, suite.evaluate(&truth)};
  diags.write_scans_csv(out / "diagnostics" / "scans.csv");
  diags.write_pair_csv(out / "diagnostics" / "scan_pair.csv");
  write_map_xy(world, out / "diagnostics" / "map_xy.csv");
  metrics.sim = {{"wall_s", seconds_since(t_start)},
                 {"world_s", world_s},
                 {"drive_s", drive_s},
                 {"sense_s", source.sense_seconds()},
                 {"methods_s", suite.busy_seconds()},
                 {"points_per_scan_median", diags.median_points()},
                 {"scan_repeatability_median", diags.median_repeatability()},
                 {"scan_thickness_median_m", diags.median_thickness_m()},
                 {"triangles", world.mesh.triangle_count()}};
  write_metrics_json(out / "metrics.json", metrics);
  check_interrupt();
  write_report_staged(out, req.out, req.plots);
  staging.commit();
  throw_if_any_failed(ext);
}

}  // namespace raydar
