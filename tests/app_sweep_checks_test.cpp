// Sweep files and sweep folders a careless or hostile user could write (issue #18): refused at
// load time, or by the Slurm and --run-index paths, before anything runs or is written.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/process.hpp"
#include "app/sweep/sweep.hpp"
#include "sim/error.hpp"
#include "tests/support/common.hpp"

namespace fs = std::filesystem;
using raydar::load_sweep;

namespace {

using ::raydar::testing::kSrc;

// A folder holding tests/data/tiny.yaml, removed first if left from an earlier run.
fs::path tiny_folder(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("raydar_sweep_checks_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  fs::copy_file(kSrc / "tests" / "data" / "tiny.yaml", d / "tiny.yaml");
  return d;
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The message of the UsageError or DataError that `f` throws ("" when it throws none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const raydar::UsageError& e) {
    return std::string("usage: ") + e.what();
  } catch (const raydar::DataError& e) {
    return std::string("data: ") + e.what();
  }
  return "";
}

const std::string kAxis = "axes:\n  - key: radar.latency_s\n    values: [0.0, 0.1]\n";

// load_sweep's error for a sweep file `body` beside tiny.yaml.
std::string load_error(const fs::path& dir, const std::string& body) {
  const fs::path f = write(dir / "s.yaml", body);
  return error_of([&] { load_sweep(f); });
}

using ::raydar::testing::has;

}  // namespace

TEST(SweepChecks, ANameOutsideTheSafeSetIsRefusedNamingTheFileLineAndKey) {
  // A newline in the name used to reach sweep.sbatch, where the next line ran as a command.
  const fs::path dir = tiny_folder("name");
  for (const std::string& name : std::vector<std::string>{"\"a\\ntouch X\"", "'x y'", "../x", "'$(touch X)'", "-rf",
                                                          ".hidden", "a/b", "'a;b'", std::string(65, 'n')}) {
    const std::string e = load_error(dir, "name: " + name + "\nbase: tiny.yaml\nseeds: 1\n" + kAxis);
    EXPECT_TRUE(has(e, "usage: " + (dir / "s.yaml").string() + ":1: name: ")) << name << ": " << e;
    EXPECT_TRUE(has(e, "A-Z a-z 0-9 _ . -")) << e;
  }
  EXPECT_TRUE(has(load_error(dir, "name: \"a\\nb\"\nbase: tiny.yaml\n" + kAxis), "\"a\\nb\" is not allowed"))
      << "escaped";
  // Without `name:`, the file's stem is the name, and the same rule applies.
  const fs::path spaced = write(dir / "my sweep.yaml", "base: tiny.yaml\nseeds: 1\n" + kAxis);
  EXPECT_TRUE(has(error_of([&] { load_sweep(spaced); }), "without `name:` it is the sweep file's name"));
  EXPECT_EQ(load_error(dir, "name: doppler_noise-v1.2\nbase: tiny.yaml\nseeds: 1\n" + kAxis), "");
}

// Found by libFuzzer: a base name longer than the system allows made fs::exists throw
// std::filesystem::error (no key named, outside raydar's errors); a base that is a folder passed.
TEST(SweepChecks, ABaseThatIsNotAReadableScenarioFileIsRefusedNamingTheKey) {
  const fs::path dir = tiny_folder("base");
  fs::create_directories(dir / "folder.yaml");
  for (const std::string& base : {std::string(5000, 'a'), std::string("folder.yaml"), std::string("absent.yaml")}) {
    const std::string e = load_error(dir, "name: s\nbase: " + base + "\nseeds: 1\n" + kAxis);
    EXPECT_TRUE(has(e, "usage: " + (dir / "s.yaml").string() + ":2: base: base scenario '")) << base.substr(0, 20) << ": " << e;
  }
  EXPECT_TRUE(has(load_error(dir, "name: s\nbase: folder.yaml\nseeds: 1\n" + kAxis), "is a directory, not a file"));
}

TEST(SweepChecks, SeedsOutsideUint64AreRefusedNotRunAsSeedZero) {
  const fs::path dir = tiny_folder("seeds");
  for (const std::string bad : {"1e300", "18446744073709551616", "1e19", "-1", "3.5", "nan"}) {
    const std::string e = load_error(dir, "name: s\nbase: tiny.yaml\nseeds: [1, " + bad + "]\n" + kAxis);
    EXPECT_TRUE(has(e, "s.yaml:3: seeds: expected a list of non-negative integers")) << bad << ": " << e;
  }
  const fs::path ok = write(
      dir / "s.yaml", "name: s\nbase: tiny.yaml\nseeds: [18446744073709551615, 18446744073709551614, 0]\n" + kAxis);
  EXPECT_EQ(load_sweep(ok).seeds, (std::vector<std::uint64_t>{18446744073709551615u, 18446744073709551614u, 0u}));
}

TEST(SweepChecks, DuplicateSeedsValuesAndKeysAreRefusedAtLoadNotAtRunTime) {
  const fs::path dir = tiny_folder("dup");
  const std::string head = "name: s\nbase: tiny.yaml\n";
  EXPECT_TRUE(has(load_error(dir, head + "seeds: [1, 2, 1]\n" + kAxis), "s.yaml:3: seeds: seed \"1\" is listed twice"));
  const std::string one = head + "seeds: 1\naxes:\n  - key: radar.latency_s\n";
  EXPECT_TRUE(has(load_error(dir, one + "    values: [0.1, 0.2, 0.10]\n"),
                  "axes[0].values: value \"0.10\" is the same as \"0.1\""));
  EXPECT_TRUE(has(load_error(dir, one + "    values: [fast, fast]\n"), "value \"fast\" is listed twice"));
  EXPECT_TRUE(has(load_error(dir, one + "    range: {from: 0.1, to: 0.1, steps: 3}\n"),
                  "axes[0].range: value \"0.1\" is listed twice"));
  // One override silently replacing another: the seed, `set`, another axis, `methods`.
  const std::string twice = one + "    values: [0.1]\n  - key: radar.latency_s\n    values: [0.2]\n";
  EXPECT_TRUE(has(load_error(dir, twice), "axes[1].key: 'radar.latency_s' overlaps 'radar.latency_s'"));
  EXPECT_TRUE(has(load_error(dir, head + "seeds: 1\naxes:\n  - key: seed\n    values: [1, 2]\n"),
                  "axes[0].key: 'seed' overlaps 'seed'"));
  EXPECT_TRUE(has(load_error(dir, head + "seeds: 1\nset: {seed: 4}\n" + kAxis), "set.seed: 'seed' overlaps 'seed'"));
  EXPECT_TRUE(has(load_error(dir, head + "seeds: 1\nset: {radar: {rate_hz: 4}}\n" + kAxis),
                  "'radar.latency_s' overlaps 'radar'"));
  EXPECT_TRUE(
      has(load_error(dir, head + "seeds: 1\nmethods: [ekf]\naxes:\n  - key: methods\n    values: [\"[icp]\"]\n"),
          "'methods' overlaps 'methods'"));
}

// Found by libFuzzer: axis values were written out as YAML text and parsed again; a scalar holding
// bytes that are not UTF-8 does not parse again, and yaml-cpp's exception escaped load_sweep.
TEST(SweepChecks, AxisValuesThatAreNotAListOrNotYamlTextAreRefusedNamingTheKey) {
  const fs::path dir = tiny_folder("values");
  const std::string head = "name: s\nbase: tiny.yaml\nseeds: 1\naxes:\n  - key: radar.latency_s\n    values: ";
  const std::string bytes(20, '\xff');
  for (const std::string& v : {bytes + "[0.0, 0.1]", std::string("0.1"), std::string("\"[0.0, 0.1]\"")}) {
    const std::string e = load_error(dir, head + v + "\n");
    EXPECT_TRUE(has(e, "usage: " + (dir / "s.yaml").string() + ":6: axes[0].values: expected a list of values"))
        << v.substr(20) << ": " << e;
  }
  EXPECT_TRUE(has(load_error(dir, head + "[" + bytes + ", 0.1]\n"), "usage: ")) << "a value that is not YAML text";
}

TEST(SweepChecks, UnknownMetricPathsAreRefusedListingTheAllowedOnes) {
  // They used to give empty columns in results.csv.
  const fs::path dir = tiny_folder("metrics");
  const std::string head = "name: s\nbase: tiny.yaml\nseeds: 1\n" + kAxis;
  const std::string e = load_error(dir, head + "metrics: [final_drift_pct, ape_trans_m.rmsee]\n");
  EXPECT_TRUE(has(e, "s.yaml:7: metrics: unknown metric path \"ape_trans_m.rmsee\"")) << e;
  EXPECT_TRUE(has(e, "allowed: final_drift_pct, ape_trans_m.rmse, ape_trans_m.mean")) << e;
  EXPECT_TRUE(has(e, "rpe_10m.rot_deg.median")) << e;
  EXPECT_TRUE(has(load_error(dir, head + "metrics: [diverged]\n"), "unknown metric path \"diverged\""));
  EXPECT_TRUE(has(load_error(dir, head + "metrics: [kitti.trans_pct, kitti.trans_pct]\n"),
                  "metric \"kitti.trans_pct\" is listed twice"));
  EXPECT_EQ(
      load_error(dir,
                 head + "metrics: [nees.mean, kitti.rot_deg_per_m, rpe_1m.trans_pct.max, estimates_outside_truth]\n"),
      "");
}

TEST(SweepChecks, ASweepAboveTheRunLimitIsRefusedBeforeAnythingIsExpanded) {
  // A 10^8-point grid used to be validated for half an hour; 10^8 x 10^5 ended in bad_alloc.
  const fs::path dir = tiny_folder("limit");
  std::string huge = "name: s\nbase: tiny.yaml\nseeds: 100000\naxes:\n";
  for (const char* k :
       {"radar.latency_s", "radar.doppler_sigma_mps", "imu.latency_s", "imu.stamp_offset_s", "radar.rate_hz"})
    huge += std::string("  - key: ") + k + "\n    range: {from: 1, to: 2, steps: 10000}\n";
  const std::string e = load_error(dir, huge);
  EXPECT_TRUE(has(e,
                  "s.yaml:5: axes: the sweep has 10000 x 10000 x 10000 x 10000 x 10000 points x "
                  "100000 seeds = more than 2^64 runs, above the limit of 100000 runs"))
      << e;
  const std::string over =
      "name: s\nbase: tiny.yaml\nseeds: 11\naxes:\n  - key: radar.latency_s\n    range: {from: 0, to: 1, "
      "steps: 100}\n  - key: imu.latency_s\n    range: {from: 0, to: 1, steps: 100}\n";
  EXPECT_TRUE(
      has(load_error(dir, over), "the sweep has 100 x 100 points x 11 seeds = 110000 runs, above the limit of 100000"));
  const std::string random =
      "name: s\nbase: tiny.yaml\nseeds: 2\ndesign: random\nsamples: 50001\naxes:\n  - key: radar.latency_s\n"
      "    range: {from: 0, to: 1}\n";
  EXPECT_TRUE(has(load_error(dir, random), "the sweep has 50001 points x 2 seeds = 100002 runs"));
}

TEST(SweepChecks, ABadCombinationOfTwoAxesOfOneSectionIsFoundAtLoad) {
  // Each value alone is valid (with the other axis at its first value); together they are not.
  const fs::path dir = tiny_folder("combination");
  const std::string e =
      load_error(dir,
                 "name: s\nbase: tiny.yaml\nseeds: 1\naxes:\n  - key: odometry.icp.preprocess.min_range_m\n"
                 "    values: [1, 50]\n  - key: odometry.icp.preprocess.max_range_m\n    values: [100, 40]\n");
  EXPECT_TRUE(has(e,
                  "the point odometry.icp.preprocess.min_range_m=50, odometry.icp.preprocess.max_range_m=40 is not "
                  "valid for base scenario "
                  "tiny.yaml"))
      << e;
  EXPECT_TRUE(has(e, "must exceed min_range_m")) << e;
}

namespace {

// A stand-in for raydar or sbatch: writes its arguments, one per line, to `record`, prints `out`.
fs::path fake_program(const fs::path& path, const fs::path& record, const std::string& out) {
  fs::create_directories(path.parent_path());
  write(path, "#!/bin/bash\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > " +
                  raydar::process::shell_quote(record.string()) + "\nprintf '%s' " + raydar::process::shell_quote(out) +
                  "\n");
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

raydar::SweepPlan tiny_plan(const fs::path& dir) {
  return load_sweep(write(dir / "s.yaml", "name: s\nbase: tiny.yaml\nseeds: 1\n" + kAxis));
}

}  // namespace

TEST(SweepChecks, SbatchScriptGivesTheRaydarExecutableExactlyTheOutPath) {
  // OUT used to be unquoted on the script's exec line: `$(...)` ran and a space split it.
  const fs::path dir = tiny_folder("sbatch");
  const fs::path out = dir / "o u t $(touch X);'q' `touch Y`";
  const fs::path exe = fake_program(dir / "bin dir $(touch Z)" / "raydar", dir / "argv", "");
  raydar::SweepOptions opt;
  opt.out = out;
  opt.slurm = true;
  opt.raydar_exe = exe.string();
  raydar::run_sweep(tiny_plan(dir), opt);
  const fs::path script = out / "sweep.sbatch";
  const std::string q = raydar::process::shell_quote(script.string());
  EXPECT_EQ(raydar::process::capture({"bash", "-n", script.string()}).exit_code, 0);
  const auto run = raydar::process::capture(
      {"bash", "-c", "cd " + raydar::process::shell_quote(dir.string()) + " && SLURM_ARRAY_TASK_ID=1 bash " + q});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_EQ(slurp(dir / "argv"), "sweep\n--run-index\n1\n-o\n" + out.string() + "\n");
  for (const char* f : {"X", "Y", "Z"}) EXPECT_FALSE(fs::exists(dir / f)) << f << " was created";
  const std::string text = slurp(script);
  EXPECT_TRUE(
      has(text, "\n#SBATCH --output=" + raydar::process::shell_quote((out / "slurm").string() + "/%A_%a.out") + "\n"))
      << text;
  EXPECT_TRUE(has(text, "\n#SBATCH --job-name='raydar-s'\n")) << text;
}

TEST(SweepChecks, ASlurmOutPathWithANewlineIsRefusedBeforeAnythingIsWritten) {
  // sbatch reads a directive from one line: the path could not be written into --output.
  const fs::path dir = tiny_folder("newline");
  raydar::SweepOptions opt;
  opt.out = dir / "a\nb";
  opt.slurm = true;
  opt.raydar_exe = "/bin/true";
  const std::string e = error_of([&] { raydar::run_sweep(tiny_plan(dir), opt); });
  EXPECT_TRUE(has(e, "usage: -o \"" + dir.string() + "/a\\nb\": sbatch reads each #SBATCH directive from one line"))
      << e;
  EXPECT_FALSE(fs::exists(opt.out));
}

TEST(SweepChecks, SubmitPassesTheScriptToSbatchAsOneArgumentWithoutAShell) {
  // `popen("sbatch --parsable " + OUT)` ran `touch X` for this OUT.
  const fs::path dir = tiny_folder("submit");
  const fs::path bin = dir / "bin";
  fake_program(bin / "sbatch", dir / "argv", "4711;cluster\n");
  const std::string path = getenv("PATH");
  setenv("PATH", (bin.string() + ":" + path).c_str(), 1);
  raydar::SweepOptions opt;
  opt.out = dir / "x;touch X;#";
  opt.slurm = opt.submit = true;
  opt.raydar_exe = "/bin/true";
  const std::string e = error_of([&] {
    const auto prev = fs::current_path();
    fs::current_path(dir);
    try {
      raydar::run_sweep(tiny_plan(dir), opt);
    } catch (...) {
      fs::current_path(prev);
      throw;
    }
    fs::current_path(prev);
  });
  setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(e, "");
  EXPECT_EQ(slurp(dir / "argv"), "--parsable\n" + (opt.out / "sweep.sbatch").string() + "\n");
  EXPECT_FALSE(fs::exists(dir / "X"));
  EXPECT_EQ(slurp(opt.out / "slurm" / "job_id"), "4711\n");
}

TEST(SweepChecks, RunIndexRefusesAPlanWhoseRunDirLeavesOut) {
  // `--run-index` used to run with --force on OUT/runs/<dir> as plan.json named it: `../../x`
  // replaced a folder outside OUT.
  const fs::path dir = tiny_folder("runindex");
  const fs::path out = dir / "out";
  raydar::SweepOptions opt;
  opt.out = out;
  opt.slurm = true;
  opt.raydar_exe = "/bin/true";
  raydar::run_sweep(tiny_plan(dir), opt);
  const std::string plan = slurp(out / "plan.json");
  fs::create_directories(dir / "victim");
  write(dir / "victim" / "keep.txt", "mine");
  for (const std::string& bad :
       std::vector<std::string>{"../../victim", (dir / "victim").string(), "p0000_s0001/../../../victim", "..", "",
                                "p0001_s0001", "runs/p0000_s0001"}) {
    nlohmann::json j = nlohmann::json::parse(plan);
    j["runs"][0]["dir"] = bad;
    write(out / "plan.json", j.dump(2));
    const std::string e = error_of([&] { raydar::run_sweep_index(out, 0, ""); });
    EXPECT_TRUE(has(e, "data: " + (out / "plan.json").string() + ": run 0: dir \"" + bad +
                           "\": not the run folder of its point and seed (expected 'p0000_s0001'"))
        << bad << ": " << e;
    EXPECT_EQ(slurp(dir / "victim" / "keep.txt"), "mine") << bad;
  }
  // A run folder (or OUT/runs) that is a symbolic link to a folder outside OUT.
  write(out / "plan.json", plan);
  fs::create_directory_symlink(dir / "victim", out / "runs" / "p0000_s0001");
  const std::string e = error_of([&] { raydar::run_sweep_index(out, 0, ""); });
  EXPECT_TRUE(has(e, "run 0: dir \"p0000_s0001\": " + (out / "runs" / "p0000_s0001").string() + " is a symbolic link"))
      << e;
  EXPECT_TRUE(has(error_of([&] { raydar::collect_sweep(out, false); }), "is a symbolic link"));
  fs::remove(out / "runs" / "p0000_s0001");
  fs::rename(out / "runs", dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", out / "runs");
  EXPECT_TRUE(has(error_of([&] { raydar::run_sweep_index(out, 0, ""); }),
                  (out / "plan.json").string() + ": " + (out / "runs").string() + " is a symbolic link"));
  EXPECT_EQ(slurp(dir / "victim" / "keep.txt"), "mine");
}
