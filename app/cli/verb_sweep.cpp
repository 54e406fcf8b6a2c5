// `raydar sweep`: sensitivity studies, locally in parallel or as a Slurm job array.
#include <iostream>

#include "app/sweep/sweep.hpp"
#include "app/cli/verbs.hpp"
#include "sim/error.hpp"

namespace raydar::cli {
namespace {
struct SweepArgs {
  std::string sweep_file, collect;
  std::filesystem::path out;
  int jobs = 1;
  long run_index = -1;
  bool slurm = false, submit = false, no_plots = false;
};
}  // namespace

Action add_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "a sensitivity study over scenario overrides and seeds, locally or on Slurm");
  cmd->add_option("sweep", a->sweep_file, "sweep YAML file")->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", a->out, "sweep output folder (runs/, results.csv, summary.csv, plots/)");
  cmd->add_option("-j,--jobs", a->jobs, "runs at once (local)")->capture_default_str()->check(CLI::Range(1, 256));
  cmd->add_flag("--slurm", a->slurm, "write plan.json and sweep.sbatch (a job array) instead of running");
  cmd->add_flag("--submit", a->submit, "with --slurm: submit the array with sbatch");
  cmd->add_option("--run-index", a->run_index, "run one entry of OUT/plan.json (what an array task does)");
  cmd->add_option("--collect", a->collect, "aggregate whatever finished in this sweep output folder");
  cmd->add_flag("--no-plots", a->no_plots, "skip plots");
  return [a]() -> int {
    if (!a->collect.empty()) {
      const CollectResult r = collect_sweep(a->collect, !a->no_plots);
      return r.failed ? 1 : 0;
    }
    if (a->out.empty()) throw UsageError("sweep: -o OUT is required");
    if (a->run_index >= 0) {
      run_sweep_index(a->out, static_cast<std::size_t>(a->run_index), "");
      return 0;
    }
    if (a->sweep_file.empty()) throw UsageError("sweep: a sweep file is required (or --run-index / --collect)");
    if (a->submit && !a->slurm) throw UsageError("sweep: --submit needs --slurm");
    const SweepPlan plan = load_sweep(a->sweep_file);
    SweepOptions opt;
    opt.out = a->out;
    opt.jobs = a->jobs;
    opt.slurm = a->slurm;
    opt.submit = a->submit;
    opt.plots = !a->no_plots;
    const std::size_t failed = run_sweep(plan, opt);
    if (failed) std::cerr << "raydar: " << failed << " run(s) failed; see " << (a->out / "runs").string() << "/*.failed\n";
    return failed ? 1 : 0;
  };
}

}  // namespace raydar::cli
