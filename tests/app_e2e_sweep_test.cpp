// `raydar sweep`: a tiny sweep locally (aggregation, resume after a kill) and on a real
// single-node Slurm (same results.csv), and bad sweep files rejected before any run.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "app/metrics_json.hpp"
#include "tests/support/e2e_runs.hpp"
#include "tests/support/process_state.hpp"

namespace fs = std::filesystem;

extern char** environ;

namespace {
using raydar::e2e::kSrc;
const fs::path kRaydar = fs::path(RAYDAR_BINARY_DIR) / "raydar";
const fs::path kSweep = kSrc / "tests" / "data" / "tiny_sweep.yaml";

fs::path scratch(const std::string& name) { return raydar::e2e::scratch("sweep_" + name); }
using raydar::e2e::slurp;

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}


std::vector<std::vector<std::string>> csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// Whether a process of group `pgid` is still running (a zombie — ended, not yet reaped — is not;
// process_ended judges each member). SIGKILL is delivered to a process blocked in the kernel (an
// fsync) only when it returns.
bool group_has_running_member(pid_t pgid) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;  // a process's folder only
    std::ifstream in(e.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 1));  // "STATE PPID PGRP …" (proc(5))
    char state = 0;
    long ppid = 0, pgrp = 0;
    if (rest >> state >> ppid >> pgrp && pgrp == pgid && !raydar::testing::process_ended(std::stoi(name))) return true;
  }
  return false;
}

// A finished run is a run folder with its metrics.json; the hidden temporary folder of a run that
// is still writing its report (or was killed doing so) is not one.
bool is_finished_run(const fs::directory_entry& e) {
  return e.path().filename().string().front() != '.' && fs::exists(e.path() / "metrics.json");
}

std::size_t finished_runs(const fs::path& out) {
  std::size_t n = 0;
  if (!fs::exists(out / "runs")) return 0;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    if (is_finished_run(e)) ++n;
  return n;
}

// Every dotted path to a number below `j` ("" for j itself).
void number_paths(const nlohmann::json& j, const std::string& prefix, std::vector<std::string>& out) {
  if (j.is_number()) out.push_back(prefix);
  if (!j.is_object()) return;
  for (auto it = j.begin(); it != j.end(); ++it) number_paths(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
}

std::string capture(const std::string& cmd) {
  std::string out;
  FILE* f = popen(cmd.c_str(), "r");
  char buf[256];
  while (f && fgets(buf, sizeof buf, f)) out += buf;
  if (f) pclose(f);
  return out;
}
}  // namespace

// One local run of the tiny sweep feeds both checks: its aggregation, and a real Slurm job array's
// results against it.
TEST(AppSweep, TinySweepAggregatesLocallyAndASlurmJobArrayGivesTheSameResults) {
  const fs::path out = scratch("local");
  ASSERT_EQ(sh(kRaydar.string() + " sweep " + kSweep.string() + " -o " + out.string() + " --jobs 2"), 0);
  const auto results = csv(out / "results.csv");
  ASSERT_EQ(results.size(), 1u + 8u * 2u);  // header + 8 runs × 2 methods
  EXPECT_EQ(results[0][2], "radar.doppler_sigma_mps");
  EXPECT_EQ(results[0][3], "radar.latency_s");
  EXPECT_EQ(results[0][6], "final_drift_pct");
  // summary.csv: the mean over the two seeds of each (point, method) equals the results' mean.
  std::map<std::pair<std::string, std::string>, std::vector<double>> drift;
  for (std::size_t i = 1; i < results.size(); ++i) drift[{results[i][1], results[i][5]}].push_back(std::stod(results[i][6]));
  const auto summary = csv(out / "summary.csv");
  ASSERT_EQ(summary.size(), 1u + 4u * 2u);
  EXPECT_EQ(summary[0][5], "final_drift_pct:mean");
  for (std::size_t i = 1; i < summary.size(); ++i) {
    const auto& v = drift.at({summary[i][0], summary[i][3]});
    ASSERT_EQ(v.size(), 2u);
    EXPECT_EQ(summary[i][4], "2");
    EXPECT_NEAR(std::stod(summary[i][5]), 0.5 * (v[0] + v[1]), 1e-6 * (1 + std::abs(v[0])));
    EXPECT_NEAR(std::stod(summary[i][6]), 0.5 * (v[0] + v[1]), 1e-6 * (1 + std::abs(v[0])));  // median of two
  }
  EXPECT_TRUE(fs::exists(out / "plots" / "final_drift_pct_vs_radar.doppler_sigma_mps.png"));
  EXPECT_TRUE(fs::exists(out / "plots" / "heatmap_imu_doppler_final_drift_pct.png"));
  // The metric paths a sweep file may name (checked at load time) are those metrics.json holds.
  const auto& allowed = raydar::method_metric_paths();
  for (const auto& e : fs::directory_iterator(out / "runs")) {
    if (!is_finished_run(e)) continue;
    const nlohmann::json m = raydar::e2e::read_json(e.path() / "metrics.json");
    for (const auto& [method, mv] : m.at("methods").items()) {
      std::vector<std::string> paths;
      number_paths(mv, "", paths);
      EXPECT_GE(paths.size(), 7u) << method;  // final drift and the APE statistics at least
      for (const auto& p : paths) EXPECT_NE(std::find(allowed.begin(), allowed.end(), p), allowed.end()) << method << ": " << p;
    }
  }

  // The same sweep as a Slurm job array on the single-node cluster of .ci/slurm-up. OUT with a
  // space: sweep.sbatch quotes it on its --output and exec lines.
  ASSERT_EQ(sh("bash " + (kSrc / ".ci" / "slurm-up").string()), 0) << "single-node Slurm did not start";
  const fs::path slurm = scratch("slurm out");
  ASSERT_EQ(sh(kRaydar.string() + " sweep " + kSweep.string() + " -o '" + slurm.string() + "' --slurm --submit --no-plots"), 0);
  const std::string job = slurp(slurm / "slurm" / "job_id").substr(0, slurp(slurm / "slurm" / "job_id").find('\n'));
  ASSERT_FALSE(job.empty());
  EXPECT_NE(slurp(slurm / "sweep.sbatch").find("#SBATCH --array=0-7"), std::string::npos);
  const auto t0 = std::chrono::steady_clock::now();
  while (!capture("squeue -h -j " + job + " 2>/dev/null").empty() && std::chrono::steady_clock::now() - t0 < std::chrono::minutes(10))
    std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(sh(kRaydar.string() + " sweep --collect '" + slurm.string() + "' --no-plots"), 0);
  EXPECT_TRUE(fs::exists(slurm / "slurm" / (job + "_0.out")));
  EXPECT_EQ(finished_runs(slurm), 8u);
  EXPECT_EQ(slurp(slurm / "results.csv"), slurp(out / "results.csv"));
  EXPECT_EQ(slurp(slurm / "summary.csv"), slurp(out / "summary.csv"));
}

TEST(AppSweep, KilledSweepResumesWithOnlyTheMissingRuns) {
  const fs::path out = scratch("resume");
  // Start the sweep in its own process group, kill the group once two runs have finished.
  pid_t pid = 0;
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<std::string> args = {kRaydar.string(), "sweep", kSweep.string(), "-o", out.string(), "--jobs", "1", "--no-plots"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, &attr, argv.data(), environ), 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (finished_runs(out) < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::minutes(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  // The sweep's runs are in its group: resume once each has ended (killed runs may stay zombies,
  // re-parented to an init that never reaps them; the resumed sweep treats those as ended).
  const auto t1 = std::chrono::steady_clock::now();
  while (group_has_running_member(pid) && std::chrono::steady_clock::now() - t1 < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_FALSE(group_has_running_member(pid)) << "a run of the killed sweep still runs 30 s after SIGKILL";
  const std::size_t done_before = finished_runs(out);
  ASSERT_GE(done_before, 2u);
  ASSERT_LT(done_before, 8u);
  std::map<std::string, fs::file_time_type> stamps;
  for (const auto& e : fs::directory_iterator(out / "runs"))
    if (is_finished_run(e)) stamps[e.path().filename()] = fs::last_write_time(e.path() / "metrics.json");
  ASSERT_EQ(sh(kRaydar.string() + " sweep " + kSweep.string() + " -o " + out.string() + " --jobs 2 --no-plots"), 0);
  EXPECT_EQ(finished_runs(out), 8u);
  for (const auto& [dir, t] : stamps) EXPECT_EQ(fs::last_write_time(out / "runs" / dir / "metrics.json"), t) << dir << " was run again";
  for (const auto& e : fs::directory_iterator(out / "runs"))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "stale temporary " << e.path();
  EXPECT_EQ(csv(out / "results.csv").size(), 17u);
}

TEST(AppSweep, BadSweepFilesFailBeforeAnyRunNamingTheKey) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  fs::copy_file(kSrc / "tests" / "data" / "tiny.yaml", dir / "tiny.yaml");
  auto check = [&](const std::string& body, const std::string& expect) {
    std::ofstream(dir / "s.yaml") << "name: bad\nbase: tiny.yaml\nseeds: 1\n" << body;
    const std::string msg = capture(kRaydar.string() + " sweep " + (dir / "s.yaml").string() + " -o " + (dir / "out").string() + " 2>&1");
    EXPECT_NE(msg.find(expect), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(dir / "out")) << "a run started for: " << body;
  };
  check("axes:\n  - key: radar.doppler_sigma_mpss\n    values: [0.1]\n", "radar.doppler_sigma_mpss");
  check("axes:\n  - key: radar.doppler_sigma_mps\n    values: []\n", "empty axis");
  check("axes:\n  - key: radar.doppler_sigma_mps\n    values: [fast]\n", "expected a number");
  check("axes: []\n", "at least one axis");
  check("axes:\n  - key: radar.latency_s\n    values: [0.1]\nsamplez: 3\n", "unknown key 'samplez'");
}
