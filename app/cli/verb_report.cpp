// `raydar report OUT`: plots, summary.md and report.html from a finished run's output folder.
#include <iostream>

#include "app/report/report.hpp"
#include "app/cli/verbs.hpp"

namespace raydar::cli {
namespace {

struct ReportArgs {
  std::string out;
  bool no_plots = false;
};

}  // namespace

Action add_report(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand("report", "plots, summary.md and report.html from a finished run's output folder");
  cmd->add_option("out", args->out, "output folder of `raydar run` or `raydar odometry`")->required();
  cmd->add_flag("--no-plots", args->no_plots, "write summary.md and report.html only (no Python/matplotlib needed)");
  return [args]() {
    report::write_report(args->out, !args->no_plots);
    const std::filesystem::path out(args->out);
    for (const auto& p : report::list_plots(out)) std::cout << (out / "plots" / p).string() << "\n";
    std::cout << (out / "summary.md").string() << "\n" << (out / "report.html").string() << "\n";
    return 0;
  };
}

}  // namespace raydar::cli
