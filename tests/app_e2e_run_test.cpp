// End-to-end: `raydar run` on the short scenarios: layout, schema, determinism, atomic output (the
// Doppler chain with ideal sensors has its own file, app_e2e_ideal_doppler_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/e2e_runs.hpp"
#include "app/run.hpp"
#include "sim/error.hpp"
#include "sim/tum.hpp"

namespace fs = std::filesystem;
using namespace raydar;

using namespace raydar::e2e;

TEST(AppRun, MineShortWritesTheDesignLayoutAndSchemaForEveryMethod) {
  const fs::path out = shared_run("mine_short");
  for (const char* f : {"scenario.resolved.yaml", "truth.tum", "metrics.json", "summary.md", "report.html",
                        "diagnostics/scans.csv", "diagnostics/scan_pair.csv", "diagnostics/map_xy.csv",
                        "plots/scan_pair.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::is_empty(out / "plots"));
  const auto m = read_json(out / "metrics.json");
  for (const char* k : {"scenario", "seed", "distance_m", "duration_s", "scans", "sim", "methods"}) EXPECT_TRUE(m.contains(k)) << k;
  EXPECT_GT(m["distance_m"].get<double>(), 250.0);
  EXPECT_GT(m["scans"].get<int>(), 100);
  const double pts = m["sim"]["points_per_scan_median"].get<double>();
  EXPECT_GT(pts, 5000.0);   // Hugin in a tunnel: ~10 000 points (the study)
  EXPECT_LT(pts, 15000.0);
  // How radar-like the scans are (docs/RADAR.md, "Scan realism"): strictly between a lidar's "every
  // point repeats on a centimetre-thin surface" and nothing repeating at all.
  const double rep = m["sim"]["scan_repeatability_median"].get<double>();
  const double thick = m["sim"]["scan_thickness_median_m"].get<double>();
  EXPECT_GT(rep, 0.05);
  EXPECT_LT(rep, 0.99);
  EXPECT_GT(thick, 0.002);
  EXPECT_LT(thick, 0.5);
  for (const char* id : {"imu_doppler", "ekf", "ekf_dampened", "ekf_lagcomp", "icp", "icp_4dof", "apdgicp",
                         "apdgicp_imu_prior", "ndt"}) {
    ASSERT_TRUE(m["methods"].contains(id)) << id;
    const auto& mm = m["methods"][id];
    for (const char* k : {"final_drift_pct", "ape_trans_m", "rpe_1m", "rpe_10m", "kitti", "nees", "runtime_ms_per_scan",
                          "diverged"})
      EXPECT_TRUE(mm.contains(k)) << id << "." << k;
    EXPECT_TRUE(fs::exists(out / "estimates" / (std::string(id) + ".tum"))) << id;
    // At most one estimate per scan; the filters start after their static initialisation (≤ 10 s).
    const std::size_t n = read_tum((out / "estimates" / (std::string(id) + ".tum")).string()).size();
    EXPECT_LE(n, std::size_t(m["scans"])) << id;
    EXPECT_GT(n, std::size_t(m["scans"]) / 2) << id;
  }
  // The study's headline on this seed: IMU+Doppler drifts under 1 %.
  EXPECT_LT(m["methods"]["imu_doppler"]["final_drift_pct"].get<double>(), 1.0);
  // The study's finding that this run reproduces (docs/RESULTS.md): scan-to-scan APDGICP and NDT
  // are worse than scan-to-submap ICP. What latency does to the EKFs is checked against the same
  // run at zero latency in app_e2e_study_test.cpp.
  for (const char* id : {"apdgicp", "ndt"})
    EXPECT_GT(metric(m, id, "final_drift_pct"), metric(m, "icp", "final_drift_pct")) << id;
  EXPECT_TRUE(m["methods"]["ekf"]["nees"].is_object());
  EXPECT_TRUE(m["methods"]["imu_doppler"]["nees"].is_null());
  // No temporary folders left beside OUT.
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".mine_short.tmp"), std::string::npos) << e.path();
}

TEST(AppRun, SameSeedGivesIdenticalFilesWhicheverMethodsRunBeside) {
  // The shipped car park run (every method) against a second run of the same seed with two of its
  // methods: the world, the drive, the scans and each method's estimate do not depend on which
  // other methods run, so every file the two share is the same byte for byte.
  const fs::path a = shared_run("carpark_short"), b = scratch("det_b");
  run_scenario(request("carpark_short.yaml", b, {"methods=[imu_doppler,icp]"}));
  for (const char* f : {"truth.tum", "estimates/imu_doppler.tum", "estimates/icp.tum", "diagnostics/scans.csv"})
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  // The resolved scenario differs in its methods line only.
  auto without_methods = [](std::string text) {
    const std::size_t at = text.find("\nmethods: ");
    return at == std::string::npos ? text : text.erase(at + 1, text.find('\n', at + 1) - at);
  };
  EXPECT_NE(slurp(a / "scenario.resolved.yaml"), slurp(b / "scenario.resolved.yaml"));
  EXPECT_EQ(without_methods(slurp(a / "scenario.resolved.yaml")), without_methods(slurp(b / "scenario.resolved.yaml")));
  auto ma = read_json(a / "metrics.json"), mb = read_json(b / "metrics.json");
  ASSERT_EQ(mb["methods"].size(), 2u);
  for (const char* id : {"imu_doppler", "icp"}) {
    for (auto* m : {&ma, &mb}) (*m)["methods"][id].erase("runtime_ms_per_scan");
    EXPECT_EQ(ma["methods"][id], mb["methods"][id]) << id;
  }
  for (auto* m : {&ma, &mb}) {
    for (const char* k : {"wall_s", "world_s", "drive_s", "sense_s", "methods_s"}) (*m)["sim"].erase(k);  // wall clock
    (*m).erase("methods");
  }
  EXPECT_EQ(ma, mb);
}

TEST(AppRun, BadKeyFailsBeforeAnyOutputNamingKeyAndLine) {
  const fs::path out = scratch("badkey");
  try {
    run_scenario(request("mine_short.yaml", out, {"radar.doppler_sigma_mpss=0.1"}));
    FAIL() << "expected a UsageError";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("radar.doppler_sigma_mpss"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(AppRun, FailureAfterStartLeavesNoOutputFolder) {
  // The report's plot step fails (no usable Python): everything before it was written to the
  // temporary folder, which must vanish with the error.
  const fs::path out = scratch("fail_late");
  RunRequest r = request("carpark_short.yaml", out, {}, true);
  r.scenario_path = (kSrc / "tests" / "data" / "tiny.yaml").string();  // the smallest run with a report
  setenv("RAYDAR_PYTHON", "/bin/false", 1);
  EXPECT_THROW(run_scenario(r), DataError);
  unsetenv("RAYDAR_PYTHON");
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".raydar_e2e_fail_late"), std::string::npos) << e.path();
}
