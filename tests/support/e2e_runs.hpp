// Shared helpers of the end-to-end tests: scratch folders, file contents, metrics.json, run requests.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/run.hpp"
#include "tests/support/common.hpp"

namespace raydar::e2e {

namespace fs = std::filesystem;

using ::raydar::testing::has;
using ::raydar::testing::kSrc;

// An empty-to-be folder under the temporary directory, removed first if left from an earlier run.
inline fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("raydar_e2e_" + name);
  fs::remove_all(p);
  return p;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// A run of scenarios/<scenario> into `out` with `--set` overrides.
inline RunRequest request(const std::string& scenario, const fs::path& out, std::vector<std::string> sets,
                          bool plots = false) {
  RunRequest r;
  r.scenario_path = (kSrc / "scenarios" / scenario).string();
  r.out = out;
  r.overrides = std::move(sets);
  r.plots = plots;
  return r;
}

// The run of scenarios/<stem>.yaml as shipped (every method, report and plots) that several e2e tests
// read instead of each making its own: <build>/e2e_runs/<stem>. ctest makes it once per invocation
// with the fixture tests E2eRun.<stem> (tests/CMakeLists.txt) before any test that needs it; a test
// executable run on its own makes it here when it is missing or older than that executable, under a
// lock so two such processes do not make it twice.
inline fs::path shared_run(const std::string& stem) {
  const fs::path dir = fs::path(RAYDAR_BINARY_DIR) / "e2e_runs", out = dir / stem;
  fs::create_directories(dir);
  struct Lock {  // released (closed) on every way out, a failed run's exception included
    int fd;
    ~Lock() { if (fd >= 0) ::close(fd); }
  } lock{::open((dir / (stem + ".lock")).c_str(), O_CREAT | O_RDWR, 0644)};
  if (lock.fd >= 0) ::flock(lock.fd, LOCK_EX);
  const fs::path metrics = out / "metrics.json";
  if (!fs::exists(metrics) || fs::last_write_time(metrics) < fs::last_write_time("/proc/self/exe")) {
    RunRequest r = request(stem + ".yaml", out, {}, true);
    r.force = true;
    run_scenario(r);
  }
  return out;
}

// metrics.json's value `key` of method `id`.
inline double metric(const nlohmann::json& m, const std::string& id, const std::string& key) {
  return m.at("methods").at(id).at(key).get<double>();
}

}  // namespace raydar::e2e
