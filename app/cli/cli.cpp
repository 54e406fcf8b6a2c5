#include <iostream>
#include <vector>

#include "app/cli/verbs.hpp"
#include "sim/error.hpp"

namespace raydar::cli {

int run(int argc, char** argv) {
  CLI::App app{"raydar: 4D-radar odometry simulator and benchmark"};
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, Action>> verbs;
  auto add = [&](Action (*make)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    Action a = make(app);
    verbs.emplace_back(app.get_subcommands({})[before], std::move(a));
  };
  add(add_run);
  add(add_world);
  add(add_drive);
  add(add_simulate);
  add(add_odometry);
  add(add_eval);
  add(add_report);
  add(add_sweep);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, action] : verbs)
      if (sub->parsed()) return action();
  } catch (const UsageError& e) {
    std::cerr << "raydar: error: " << e.what() << "\n";
    return 2;
  } catch (const DataError& e) {
    std::cerr << "raydar: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "raydar: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}

}  // namespace raydar::cli
