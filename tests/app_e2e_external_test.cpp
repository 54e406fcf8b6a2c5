// External methods end to end (docs/YOUR_METHOD.md): the shipped Python example scored beside the
// built-ins on mine_short, a failing command beside a working one (the others' results written,
// exit 1), `raydar odometry` on a recorded dataset and its bag, and a sweep whose base scenario
// names an external method by a path relative to its own folder.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <thread>
#include <fstream>
#include <sstream>

#include "app/process.hpp"
#include "tests/support/process_state.hpp"
#include "tests/support/e2e_runs.hpp"

namespace fs = std::filesystem;
using raydar::e2e::kSrc;
using raydar::e2e::read_json;
using raydar::e2e::slurp;

namespace {

const fs::path kRaydar = fs::path(RAYDAR_BINARY_DIR) / "raydar";

// The Python example's final drift on mine_short stays under this (measured 0.55 % at commit
// 733d56f, imu_doppler 0.55 %): a regression of its Doppler fit or of its input shows here.
constexpr double kPythonDriftBoundPct = 1.5;

fs::path scratch(const std::string& name) {
  const fs::path d = raydar::e2e::scratch("external_" + name);
  fs::create_directories(d);
  return d;
}

struct Ran {
  int rc;
  std::string log;  // stdout and stderr
};

Ran run_raydar(const fs::path& dir, std::vector<std::string> args) {
  args.insert(args.begin(), kRaydar.string());
  const fs::path log = dir / "raydar.log";
  const int rc = raydar::process::run(args, raydar::process::Output::log(log));
  return {rc, slurp(log)};
}

using ::raydar::testing::has;

// A file `name` inside a hidden temporary folder of `dir` (a staging folder .OUT.tmp-PID@HOST).
bool in_a_staging_folder(const fs::path& dir, const fs::path& name) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().front() == '.' && fs::exists(e.path() / name)) return true;
  return false;
}

using raydar::testing::process_ended;

// tests/data/tiny.yaml with its `methods:` line replaced, written to dir/name.
fs::path tiny_with(const fs::path& dir, const std::string& methods_yaml, const std::string& name = "tiny.yaml") {
  std::ifstream in(kSrc / "tests" / "data" / "tiny.yaml");
  std::ofstream out(dir / name);
  for (std::string line; std::getline(in, line);) out << (line.rfind("methods:", 0) == 0 ? methods_yaml : line) << "\n";
  return dir / name;
}

// A stand-in method that needs no dataset parsing: a straight line through the run's first 4 s.
const char* kLine = "{id: line, command: \"sh -c 'printf \\\"0.5 0 0 0 0 0 0 1\\\\n4 1 0 0 0 0 0 1\\\\n\\\" > \\\"$0\\\"' {estimate}\"}";

// metrics.json's method ids in the file's order.
std::vector<std::string> method_ids(const fs::path& metrics) {
  std::vector<std::string> k;
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(slurp(metrics));
  for (const auto& [key, v] : j.at("methods").items()) k.push_back(key);
  return k;
}

}  // namespace

TEST(ExternalE2e, ThePythonExampleIsScoredBesideTheBuiltInsWithinItsDriftBound) {
  const fs::path d = scratch("python");
  const Ran r = run_raydar(d, {"run", (kSrc / "scenarios" / "examples" / "mine_short_external.yaml").string(), "-o",
                           (d / "out").string()});
  ASSERT_EQ(r.rc, 0) << r.log;
  const nlohmann::json m = read_json(d / "out" / "metrics.json");
  EXPECT_EQ(method_ids(d / "out" / "metrics.json"), (std::vector<std::string>{"imu_doppler", "ekf", "doppler_ahrs_py"}));
  const nlohmann::json& py = m.at("methods").at("doppler_ahrs_py");
  EXPECT_EQ(py.at("status"), "ok");
  EXPECT_FALSE(py.at("diverged").get<bool>());
  EXPECT_LT(py.at("final_drift_pct").get<double>(), kPythonDriftBoundPct);
  EXPECT_LT(py.at("ape_trans_m").at("rmse").get<double>(), 5.0);
  EXPECT_GT(py.at("runtime_ms_per_scan").get<double>(), 0.0);
  EXPECT_GT(m.at("sim").at("methods_s").at("doppler_ahrs_py").get<double>(), 0.0);
  // Scored like a built-in: its estimate, its log, its row and plots; its input is gone.
  EXPECT_TRUE(fs::exists(d / "out" / "estimates" / "doppler_ahrs_py.tum"));
  EXPECT_TRUE(has(slurp(d / "out" / "logs" / "doppler_ahrs_py.log"), "1401 poses from 1401 scans"));
  EXPECT_TRUE(has(slurp(d / "out" / "summary.md"), "| doppler_ahrs_py |") || has(slurp(d / "out" / "summary.md"), "**doppler_ahrs_py**"));
  EXPECT_TRUE(has(slurp(d / "out" / "report.html"), "data-method=\"doppler_ahrs_py\""));
  EXPECT_TRUE(fs::exists(d / "out" / "plots" / "trajectories.png"));
  EXPECT_FALSE(fs::exists(d / "out" / "external" / "input_files"));
}

TEST(ExternalE2e, AFailingCommandLeavesTheOthersScoredSaysWhyAndExits1) {
  const fs::path d = scratch("failing");
  const fs::path s = tiny_with(d, std::string("methods: [imu_doppler, ") + kLine +
                                      ", {id: broken, command: \"sh -c 'echo broken here; exit 4'\"}]");
  const Ran r = run_raydar(d, {"run", s.string(), "-o", (d / "out").string(), "--no-plots"});
  EXPECT_EQ(r.rc, 1) << r.log;
  EXPECT_TRUE(has(r.log, "external method 'broken' failed with exit code 4 (its output: " +
                             (d / "out" / "logs" / "broken.log").string() + ")"))
      << r.log;
  const nlohmann::json m = read_json(d / "out" / "metrics.json");
  EXPECT_EQ(method_ids(d / "out" / "metrics.json"), (std::vector<std::string>{"imu_doppler", "line", "broken"}));
  EXPECT_TRUE(m.at("methods").at("imu_doppler").at("final_drift_pct").is_number());
  EXPECT_EQ(m.at("methods").at("line").at("status"), "ok");
  EXPECT_TRUE(m.at("methods").at("line").at("final_drift_pct").is_number());
  const nlohmann::json& b = m.at("methods").at("broken");
  EXPECT_EQ(b.at("status"), "failed");
  EXPECT_TRUE(has(b.at("error").get<std::string>(), "logs/broken.log"));
  EXPECT_TRUE(b.at("final_drift_pct").is_null());
  EXPECT_EQ(slurp(d / "out" / "logs" / "broken.log"), "broken here\n");
  EXPECT_FALSE(fs::exists(d / "out" / "estimates" / "broken.tum"));
  EXPECT_TRUE(has(slurp(d / "out" / "summary.md"), "`broken` gave no estimate (status failed"));
  EXPECT_TRUE(has(slurp(d / "out" / "summary.md"), "| broken | – | – | – | – | – | – | – | failed |"));
}

TEST(ExternalE2e, OdometryRunsExternalMethodsOnADatasetAndOnItsBag) {
  const fs::path d = scratch("odometry");
  const fs::path s = tiny_with(d, "methods: [imu_doppler]");
  ASSERT_EQ(run_raydar(d, {"simulate", s.string(), "-o", (d / "ds").string()}).rc, 0);
  // Methods from a file beside the data: a bag reader and a files reader; --methods picks two.
  std::ofstream(d / "methods.yaml")
      << "methods:\n  - imu_doppler\n  - " << kLine
      << "\n  - {id: bagcheck, input: bag, command: \"sh -c 'test -f \\\"$0\\\" && cp line.tum \\\"$1\\\"' {bag} {estimate}\"}\n";
  std::ofstream(d / "line.tum") << "0.5 0 0 0 0 0 0 1\n4 1 0 0 0 0 0 1\n";
  const Ran r = run_raydar(d, {"odometry", (d / "ds").string(), "--scenario", (d / "methods.yaml").string(), "--methods",
                           "bagcheck,imu_doppler", "-o", (d / "out").string(), "--no-plots"});
  ASSERT_EQ(r.rc, 0) << r.log;
  const nlohmann::json m = read_json(d / "out" / "metrics.json");
  EXPECT_EQ(method_ids(d / "out" / "metrics.json"), (std::vector<std::string>{"imu_doppler", "bagcheck"}));
  EXPECT_EQ(m.at("methods").at("bagcheck").at("status"), "ok");
  EXPECT_TRUE(m.at("methods").at("bagcheck").at("final_drift_pct").is_number());
  // An id that is neither built in nor in the file is refused before anything runs.
  const Ran bad = run_raydar(d, {"odometry", (d / "ds").string(), "--scenario", (d / "methods.yaml").string(), "--methods",
                             "nope", "-o", (d / "out2").string()});
  EXPECT_EQ(bad.rc, 2);
  EXPECT_TRUE(has(bad.log, "unknown odometry method 'nope'")) << bad.log;
}

TEST(ExternalE2e, ASweepRunsTheBasesExternalMethodFromTheBasesFolderAndCollectsAFailedOne) {
  const fs::path d = scratch("sweep");
  fs::create_directories(d / "base");
  // The method: a script beside the base scenario, named relative to it; it fails for seed 2.
  std::ofstream(d / "base" / "line.sh")
      << "#!/bin/sh\ntest \"$2\" = 2 && { echo seed two fails; exit 5; }\nprintf '0.5 0 0 0 0 0 0 1\\n4 1 0 0 0 0 0 1\\n' > \"$1\"\n";
  fs::permissions(d / "base" / "line.sh", fs::perms::owner_all);
  tiny_with(d / "base", "methods: [imu_doppler, {id: script, command: \"./line.sh {estimate} {seed}\"}]");
  std::ofstream(d / "sweep.yaml") << "name: ext\nbase: base/tiny.yaml\nseeds: 2\naxes:\n  - key: radar.latency_s\n    values: [0.0]\n"
                                     "metrics: [final_drift_pct]\n";
  const Ran r = run_raydar(d, {"sweep", (d / "sweep.yaml").string(), "-o", (d / "out").string(), "--no-plots"});
  EXPECT_EQ(r.rc, 1) << r.log;  // one run's method failed
  EXPECT_TRUE(fs::exists(d / "out" / "runs" / "p0000_s0002.failed"));
  EXPECT_TRUE(has(slurp(d / "out" / "runs" / "p0000_s0002" / "logs" / "script.log"), "seed two fails"));
  const std::string results = slurp(d / "out" / "results.csv");
  std::istringstream rows(results);
  int script_rows = 0;
  for (std::string line; std::getline(rows, line);) {
    if (!has(line, ",script,")) continue;
    ++script_rows;
    const std::string drift = line.substr(line.find(",script,") + 8);
    if (has(line, ",1,script,")) EXPECT_NE(drift.substr(0, 1), ",") << line;  // seed 1: a number
    else EXPECT_EQ(drift, ",false") << line;                                // seed 2: none
  }
  EXPECT_EQ(script_rows, 2) << results;
}

TEST(ExternalE2e, CtrlCWhileACommandRunsEndsItAndLeavesNoOutput) {
  const fs::path d = scratch("sigint");
  const fs::path s = tiny_with(d, "methods: [imu_doppler, {id: slow, command: \"sh -c 'echo $$ > slow.pid; exec sleep 120'\"}]");
  const pid_t pid = raydar::process::spawn({kRaydar.string(), "run", s.string(), "-o", (d / "out").string(), "--no-plots"},
                                           raydar::process::Output::log(d / "raydar.log"));
  // Ctrl-C once the command runs (its log exists in the staging folder and it wrote its pid).
  for (int i = 0; i < 12000 && !(in_a_staging_folder(d, "logs/slow.log") && fs::exists(d / "slow.pid")); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(d / "slow.pid")) << slurp(d / "raydar.log");
  ::kill(pid, SIGINT);
  EXPECT_EQ(raydar::process::wait(pid), 128 + SIGINT) << slurp(d / "raydar.log");
  std::ifstream pf(d / "slow.pid");
  pid_t slow = 0;
  pf >> slow;
  ASSERT_GT(slow, 0);
  EXPECT_TRUE(process_ended(slow));
  EXPECT_FALSE(fs::exists(d / "out"));
  EXPECT_FALSE(in_a_staging_folder(d, "logs"));
}
