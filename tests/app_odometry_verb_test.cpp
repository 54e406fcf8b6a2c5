// `raydar odometry` on a small synthetic dataset folder: what it accepts from a scenario, what it
// writes when a method cannot be scored, and how it scores against truth covering only part of the run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/run.hpp"
#include "app/suite.hpp"
#include "sim/tum.hpp"
#include "tests/support/cli_run.hpp"
#include "tests/support/recording_streams.hpp"
#include "tests/support/common.hpp"

namespace fs = std::filesystem;
using namespace raydar;

namespace {

using ::raydar::testing::kSrc;

using Result = raydar::testing::CliResult;
using raydar::testing::raydar_cli;

// A dataset folder (with its truth.tum) of the synthetic stream, `edit`ed first.
fs::path write_dataset(const std::string& name, void (*edit)(raydar::testing::Synthetic&) = nullptr) {
  const fs::path dir = raydar::testing::fresh_dir("odo_" + name);
  raydar::testing::Synthetic s = raydar::testing::make_synthetic(2.0);
  if (edit) edit(s);
  DatasetWriter w(dir, DatasetOptions{}, s.calibration);
  raydar::testing::write_synthetic(w, s);
  w.finish();
  return dir;
}

nlohmann::ordered_json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::ordered_json::parse(in);
}

fs::path write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(OdometryVerb, ShippedScenarioSelectsItsMethodsAndNamesTheSectionsItDoesNotUse) {
  const fs::path data = write_dataset("full"), out = raydar::testing::fresh_dir("odo_full_out");
  const Result r = raydar_cli({"odometry", data.string(), "-o", out.string(), "--scenario",
                               (kSrc / "scenarios" / "mine_short.yaml").string(), "--no-plots"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("mine_short.yaml: not used by `raydar odometry`"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("name, world, vehicle, radar, imu, export"), std::string::npos) << r.err;
  const nlohmann::ordered_json m = read_json(out / "metrics.json");
  std::vector<std::string> ids;
  for (const auto& [id, v] : m.at("methods").items()) ids.push_back(id);
  EXPECT_EQ(ids, (std::vector<std::string>{"imu_doppler", "ekf", "ekf_dampened", "ekf_lagcomp", "icp", "icp_4dof",
                                           "apdgicp", "apdgicp_imu_prior", "ndt"}));
  EXPECT_EQ(m.at("seed"), 1);
  fs::remove_all(data);
  fs::remove_all(out);
}

TEST(OdometryVerb, ScenarioTyposInUsedSectionsAndUnknownTopLevelKeysAreUsageErrors) {
  const fs::path data = write_dataset("typo"), out = raydar::testing::fresh_dir("odo_typo_out");
  const fs::path dir = raydar::testing::fresh_dir("odo_typo_yaml");
  fs::create_directories(dir);
  const std::string full = "name: x\nworld: { kind: mine }\nradar: { preset: hugin_a3 }\nmethods: [ekf]\n";
  struct Case {
    std::string yaml, key;
  } cases[] = {{full + "odometry: { ekf: { bogus: 1 } }\n", "odometry.ekf.bogus"},
               {full + "odometry: { ekff: {} }\n", "odometry.ekff"},
               {full + "wrld: { kind: mine }\n", "'wrld'"},
               {"methods: [ekf, icpp]\n", "icpp"}};
  for (const Case& c : cases) {
    const fs::path yaml = write_text(dir / "s.yaml", c.yaml);
    const Result r = raydar_cli({"odometry", data.string(), "-o", out.string(), "--scenario", yaml.string(), "--no-plots"});
    EXPECT_EQ(r.rc, 2) << c.yaml;
    EXPECT_NE(r.err.find(yaml.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.yaml;
  }
  fs::remove_all(data);
  fs::remove_all(dir);
}

// #18 item 8: a method with fewer than 2 finite estimates (no scans, one scan) has null metrics and
// says why; the run succeeds and `raydar report` reads the metrics.json it wrote.
TEST(OdometryVerb, MethodWithFewerThanTwoEstimatesHasNullMetricsAndAReasonTheReportReads) {
  struct Case {
    const char* name;
    void (*edit)(raydar::testing::Synthetic&);
  } cases[] = {{"no_scans", [](raydar::testing::Synthetic& s) { s.scans.clear(); }},
               {"one_scan", [](raydar::testing::Synthetic& s) { s.scans.resize(1); }}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path data = write_dataset(c.name, c.edit), out = raydar::testing::fresh_dir(std::string("odo_out_") + c.name);
    const Result r = raydar_cli({"odometry", data.string(), "-o", out.string(), "--methods", "imu_doppler,ekf,icp", "--no-plots"});
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << r.err;
    const nlohmann::ordered_json m = read_json(out / "metrics.json");
    for (const char* id : {"imu_doppler", "ekf", "icp"}) {
      const auto& e = m.at("methods").at(id);
      EXPECT_TRUE(e.at("final_drift_pct").is_null()) << id;
      EXPECT_TRUE(e.at("rpe_1m").is_null()) << id;
      ASSERT_TRUE(e.contains("no_metrics_reason")) << id;
      EXPECT_NE(e.at("no_metrics_reason").get<std::string>().find("finite estimate"), std::string::npos) << id;
    }
    EXPECT_TRUE(fs::exists(out / "summary.md"));
    const Result rep = raydar_cli({"report", out.string(), "--no-plots"});
    EXPECT_EQ(rep.rc, 0) << rep.err;
    fs::remove_all(data);
    fs::remove_all(out);
  }
}

TEST(OdometryVerb, ReportErrorInTheStagingFolderNamesTheFinalOutput) {
  const fs::path staged = raydar::testing::fresh_dir("odo_staged");
  fs::create_directories(staged);
  write_text(staged / "metrics.json", "{");
  try {
    write_report_staged(staged, "runs/OUT", false);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("runs/OUT/metrics.json"), std::string::npos) << msg;
    EXPECT_EQ(msg.find(staged.string()), std::string::npos) << msg;
  }
  fs::remove_all(staged);
}

// #18 item 9: estimates are scored only against truth that covers their time. imu_doppler gives an
// estimate at every scan; the EKFs never leave their static init on this stream, whose random
// Doppler (σ 3 m/s) gives no ego-velocity.
TEST(OdometryVerb, TruthWithNoTimeOverlapIsDataErrorNamingBothSpans) {
  const fs::path data = write_dataset("no_overlap"), out = raydar::testing::fresh_dir("odo_no_overlap_out");
  PoseTrajectory truth = read_tum((data / "truth.tum").string());
  for (auto& p : truth) p.t += 1000.0;
  const fs::path truth_file = data / "late_truth.tum";
  write_tum(truth_file.string(), truth);
  const Result r = raydar_cli({"odometry", data.string(), "-o", out.string(), "--truth", truth_file.string(),
                               "--methods", "imu_doppler", "--no-plots"});
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_NE(r.err.find(truth_file.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("t = [1000.000000, 1002.000000] s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("and the estimates t = [-0.005000, 1.995000] s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no time overlap"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(data);
}

TEST(OdometryVerb, TruthCoveringPartOfTheRunScoresOnlyTheEstimatesInsideItAndCountsTheOthers) {
  const fs::path data = write_dataset("partial"), out = raydar::testing::fresh_dir("odo_partial_out");
  PoseTrajectory truth = read_tum((data / "truth.tum").string()), first_half;
  for (const auto& p : truth)
    if (p.t <= 1.0 + 1e-9) first_half.push_back(p);
  const fs::path truth_file = data / "half_truth.tum";
  write_tum(truth_file.string(), first_half);
  const Result r = raydar_cli({"odometry", data.string(), "-o", out.string(), "--truth", truth_file.string(),
                               "--methods", "imu_doppler", "--no-plots"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const nlohmann::ordered_json m = read_json(out / "metrics.json");
  for (const char* id : {"imu_doppler"}) {
    std::size_t later = 0;
    for (const auto& p : read_tum((out / "estimates" / (std::string(id) + ".tum")).string()))
      later += p.t > 1.0 + kTruthSpanTolerance_s ? 1 : 0;
    ASSERT_GT(later, 5u) << id;
    const auto& e = m.at("methods").at(id);
    ASSERT_TRUE(e.contains("estimates_outside_truth")) << id;
    EXPECT_EQ(e.at("estimates_outside_truth").get<std::size_t>(), later) << id;
    EXPECT_FALSE(e.at("ape_trans_m").is_null()) << id;
  }
  fs::remove_all(data);
  fs::remove_all(out);
}
