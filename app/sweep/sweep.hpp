#pragma once
// Sensitivity studies: a sweep file names a base scenario, axes of overrides, seeds and metrics;
// every (point, seed) is one `raydar run`, locally in parallel processes or as a Slurm job array.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace raydar {

struct SweepAxis {
  std::string key;                  // scenario key path, e.g. radar.doppler_sigma_mps
  std::vector<std::string> values;  // YAML scalars as written (grid), or sampled values (random)
  bool numeric = false;
  double lo = 0, hi = 0;            // range bounds (random design)
};

struct SweepRun {
  std::size_t index = 0;   // position in the plan; the Slurm array task id
  std::size_t point = 0;   // index of the axes point
  std::uint64_t seed = 1;
  std::vector<std::string> values;     // one per axis
  std::vector<std::string> overrides;  // key=value for raydar run
  std::string dir;                     // runs/p0003_s0002
};

struct SweepPlan {
  std::string name;
  std::filesystem::path sweep_file, base_scenario;
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> methods;    // empty: the base scenario's
  std::vector<std::string> metrics;    // dotted paths into metrics.json's per-method objects
  std::vector<std::string> fixed;      // overrides applied to every run
  std::vector<SweepRun> runs;
};

// Parses and validates a sweep file: every axis key is checked against the base scenario (a dry
// load with that override) before any run starts. Errors name the sweep file, line and key.
SweepPlan load_sweep(const std::filesystem::path& sweep_file);

struct SweepOptions {
  std::filesystem::path out;
  int jobs = 1;
  bool slurm = false;   // write plan + sbatch script instead of running
  bool submit = false;  // with slurm: call sbatch
  bool plots = true;
  std::string raydar_exe;  // the binary children run (default: this process's)
};

// Runs every missing run (a run folder is complete or absent; failures are recorded in
// runs/<dir>.failed and retried on the next call), then aggregates. Returns the number of failed runs.
std::size_t run_sweep(const SweepPlan& plan, const SweepOptions& opt);
// One run of the plan stored in OUT/plan.json (what a Slurm array task executes).
void run_sweep_index(const std::filesystem::path& out, std::size_t index, const std::string& raydar_exe);
// Aggregates whatever finished: results.csv, summary.csv, plots. Returns (finished, failed, missing).
struct CollectResult {
  std::size_t finished = 0, failed = 0, missing = 0;
};
CollectResult collect_sweep(const std::filesystem::path& out, bool plots);

}  // namespace raydar
