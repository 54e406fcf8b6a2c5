// `raydar run` (the whole pipeline) and `raydar simulate` (the dataset alone).
#include "app/run.hpp"
#include "app/cli/verbs.hpp"

namespace raydar::cli {
namespace {

struct RunArgs {
  RunRequest req;
  std::vector<std::string> sets;
  bool no_plots = false, quiet = false;
};

void add_common(CLI::App* cmd, RunArgs& a) {
  cmd->add_option("scenario", a.req.scenario_path, "scenario YAML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", a.req.out, "output folder (written atomically)")->required();
  cmd->add_option("--set", a.sets, "override a scenario key: key.path=value (repeatable)");
  cmd->add_flag("--force", a.req.force, "replace an existing output folder");
  cmd->add_flag("-q,--quiet", a.quiet, "no progress line");
}

}  // namespace

Action add_run(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "world → drive → sense → odometry suite → metrics → report");
  add_common(cmd, *a);
  cmd->add_flag("--no-plots", a->no_plots, "skip the matplotlib plots (summary and HTML are still written)");
  return [a]() {
    a->req.overrides = a->sets;
    a->req.stage = RunStage::Run;
    a->req.progress = !a->quiet;
    a->req.plots = !a->no_plots;
    run_scenario(a->req);
    return 0;
  };
}

Action add_simulate(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("simulate", "the dataset alone: truth, IMU, radar scans as files and a ROS1 bag");
  add_common(cmd, *a);
  return [a]() {
    a->req.overrides = a->sets;
    a->req.stage = RunStage::Simulate;
    a->req.progress = !a->quiet;
    run_scenario(a->req);
    return 0;
  };
}

}  // namespace raydar::cli
