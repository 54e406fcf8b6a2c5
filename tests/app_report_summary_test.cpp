// summary.md and report.html from metrics.json alone (no Python, no browser): the table's numbers,
// the sentences' decisions, and clear errors on bad input.
#include <gtest/gtest.h>

#include <algorithm>

#include "app/report/report.hpp"
#include "app/cli/verbs.hpp"
#include "sim/error.hpp"
#include "tests/support/report_fixture.hpp"

namespace raydar {
namespace {

using test::HandMethod;
using test::read_text;
using test::run_json;
using test::TempDir;
using test::write_metrics;

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

// The mine-like outcome: the Doppler chain wins, scan-to-scan matching diverges, a filter that
// "diverged" is excluded even though its (meaningless) drift number is the lowest.
std::vector<HandMethod> mine_like() {
  return {
      {"imu_doppler", 0.30, 3.21, 1.10, 0.020, 0.80, 0.150, 0.05, false},
      {"ekf", 0.10, 1.00, 1.00, 0.010, 0.70, 0.100, 0.40, true},
      {"icp", 1.20, 9.87, 2.40, 0.050, 1.90, 0.420, 6.50, false},
      {"icp_4dof", 0.90, 7.50, 2.10, 0.045, 1.70, 0.380, 6.10, false},
      {"ndt", 45.0, 300.0, 30.0, 1.500, 28.0, 9.000, 12.0, true},
  };
}

TEST(ReportSummary, WinnerIsLowestFinalDriftAmongMethodsThatDidNotDiverge) {
  TempDir dir;
  write_metrics(dir.path, run_json("mine_short", mine_like()));
  const auto run = report::read_run_summary(dir.path);
  ASSERT_EQ(run.methods.size(), 5u);
  ASSERT_TRUE(report::winner(run).has_value());
  EXPECT_EQ(run.methods[*report::winner(run)].id, "imu_doppler");
  const auto s = report::summary_sentences(run);
  ASSERT_GE(s.size(), 1u);
  EXPECT_EQ(s[0],
            "`imu_doppler` won: final drift 0.30 % of the 251 m path, APE RMSE 3.21 m. Runner-up: `icp_4dof` at "
            "0.90 % (3.0× the winner's).");
  EXPECT_TRUE(contains(joined(s), "`ekf`, `ndt` diverged and are left out of the ranking."));
}

TEST(ReportSummary, DopplerAgainstScanMatchingComparesTheBestOfEachFamily) {
  TempDir dir;
  write_metrics(dir.path, run_json("mine_short", mine_like()));
  const auto s = joined(report::summary_sentences(report::read_run_summary(dir.path)));
  // Best non-diverged Doppler: imu_doppler 0.30 %; best scan matcher: icp_4dof 0.90 % → 3.0×.
  EXPECT_TRUE(contains(s, "In final drift the Doppler methods win: the best of them (`imu_doppler`, 0.30 %) is 3.0× "
                          "lower than the best scan matcher (`icp_4dof`, 0.90 %)."))
      << s;
  // RPE 10 m rotation: imu_doppler 0.150 deg against icp_4dof 0.380 deg → 2.5×.
  EXPECT_TRUE(contains(s, "In RPE 10 m rotation (median) the Doppler methods win: the best of them (`imu_doppler`, "
                          "0.150 deg) is 2.5× lower than the best scan matcher (`icp_4dof`, 0.380 deg)."))
      << s;
  EXPECT_TRUE(contains(s, "Fastest: `imu_doppler` at 0.05 ms per scan.")) << s;
  // imu_doppler also has the lowest APE among the non-diverged: no separate APE sentence.
  EXPECT_FALSE(contains(s, "By APE RMSE")) << s;
}

TEST(ReportSummary, CarParkLikeRunSaysScanMatchingWinsRotation) {
  TempDir dir;
  write_metrics(dir.path, run_json("carpark_short", {
                                                        {"imu_doppler", 2.0, 4.0, 3.0, 0.30, 2.5, 1.20, 0.05, false},
                                                        {"ekf", 1.9, 3.5, 2.9, 0.28, 2.4, 1.12, 0.30, false},
                                                        {"icp", 1.8, 2.0, 2.0, 0.10, 1.5, 0.40, 5.00, false},
                                                    }));
  const auto s = joined(report::summary_sentences(report::read_run_summary(dir.path)));
  // 1.9 vs 1.8 is within the 1.1 ratio: "about the same".
  EXPECT_TRUE(contains(s, "In final drift the best Doppler method (`ekf`, 1.90 %) and the best scan matcher (`icp`, "
                          "1.80 %) are about the same."))
      << s;
  EXPECT_TRUE(contains(s, "In RPE 10 m rotation (median) scan matching wins: the best scan matcher (`icp`, 0.400 deg) "
                          "is 2.8× lower than the best Doppler method (`ekf`, 1.120 deg)."))
      << s;
  EXPECT_TRUE(contains(s, "No method diverged.")) << s;
  // icp wins on drift and on APE: no APE sentence.
  EXPECT_EQ(s.rfind("`icp` won: final drift 1.80 %", 0), 0u) << s;
}

TEST(ReportSummary, ApeSentenceAppearsWhenApeDisagreesWithDrift) {
  TempDir dir;
  write_metrics(dir.path, run_json("x", {
                                            {"imu_doppler", 0.5, 6.0, {}, {}, {}, {}, 0.1, false},
                                            {"icp", 0.8, 2.5, {}, {}, {}, {}, 5.0, false},
                                        }));
  const auto s = joined(report::summary_sentences(report::read_run_summary(dir.path)));
  EXPECT_TRUE(contains(s, "By APE RMSE `icp` is best (2.50 m against 6.00 m for `imu_doppler`).")) << s;
  // Without RPE numbers there is no rotation sentence.
  EXPECT_FALSE(contains(s, "RPE 10 m rotation")) << s;
}

TEST(ReportSummary, RatioOfNearZeroNumbersIsNotQuoted) {
  TempDir dir;
  // A noise-free Doppler chain: RPE 10 m rotation 1e-7 deg against 0.3 deg.
  write_metrics(dir.path, run_json("ideal", {
                                                {"imu_doppler", 0.01, 0.02, {}, {}, {}, 1e-7, 0.1, false},
                                                {"icp", 0.50, 1.00, {}, {}, {}, 0.3, 5.0, false},
                                            }));
  const auto s = joined(report::summary_sentences(report::read_run_summary(dir.path)));
  EXPECT_TRUE(contains(s, "the best of them (`imu_doppler`, 0.000 deg) is more than 100× lower than the best scan "
                          "matcher (`icp`, 0.300 deg)."))
      << s;
  EXPECT_TRUE(contains(s, "(`imu_doppler`, 0.01 %) is 50.0× lower than the best scan matcher (`icp`, 0.50 %).")) << s;
}

TEST(ReportSummary, EveryMethodDivergedMeansNoWinner) {
  TempDir dir;
  write_metrics(dir.path, run_json("x", {
                                            {"apdgicp", 30.0, 90.0, {}, {}, {}, {}, 8.0, true},
                                            {"ndt", 20.0, 80.0, {}, {}, {}, {}, 9.0, true},
                                        }));
  const auto run = report::read_run_summary(dir.path);
  EXPECT_FALSE(report::winner(run).has_value());
  const auto s = report::summary_sentences(run);
  EXPECT_EQ(s[0], "Every method diverged (or has no drift number): there is no winner.");
  EXPECT_EQ(s[1], "`apdgicp`, `ndt` diverged and are left out of the ranking.");
}

TEST(ReportSummary, MarkdownTableRowsCarryTheNumbersAndDashesForEmptyStatistics) {
  TempDir dir;
  auto methods = mine_like();
  methods.push_back({"ekf_lagcomp", {}, {}, {}, {}, {}, {}, {}, false});  // nulls everywhere
  write_metrics(dir.path, run_json("mine_short", methods));
  report::write_summary_md(dir.path);
  const std::string md = read_text(dir.path / "summary.md");
  EXPECT_TRUE(contains(md, "# raydar run: mine_short\n"));
  EXPECT_TRUE(contains(md, "- seed 7; 251.3 m in 60.0 s; 300 scans\n"));
  EXPECT_TRUE(contains(md, "| **imu_doppler** | 0.30 | 3.21 | 1.10 | 0.020 | 0.80 | 0.150 | 0.05 | no |\n")) << md;
  EXPECT_TRUE(contains(md, "| icp | 1.20 | 9.87 | 2.40 | 0.050 | 1.90 | 0.420 | 6.50 | no |\n")) << md;
  EXPECT_TRUE(contains(md, "| ndt | 45.00 | 300.00 | 30.00 | 1.500 | 28.00 | 9.000 | 12.00 | yes |\n")) << md;
  EXPECT_TRUE(contains(md, "| ekf_lagcomp | – | – | – | – | – | – | – | no |\n")) << md;
  EXPECT_TRUE(contains(md, "- `imu_doppler` won: final drift 0.30 %")) << md;
  // One table row per method, in metrics.json order.
  EXPECT_LT(md.find("imu_doppler** |"), md.find("| ekf |"));
  EXPECT_LT(md.find("| ekf |"), md.find("| icp |"));
  EXPECT_FALSE(contains(md, "## Plots"));  // none drawn yet
}

TEST(ReportSummary, WritesAtomicallyAndLeavesNoTemporaryFiles) {
  TempDir dir;
  write_metrics(dir.path, run_json("x", mine_like()));
  report::write_summary_md(dir.path);
  report::write_report_html(dir.path);
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"metrics.json", "report.html", "summary.md"}));
}

TEST(ReportErrors, MissingMetricsJsonIsDataErrorNamingTheFile) {
  TempDir dir;
  const std::string expected = (dir.path / "metrics.json").string() + ": not found";
  for (auto f : {&report::write_summary_md, &report::write_report_html, &report::run_plots}) {
    try {
      f(dir.path);
      FAIL() << "no DataError";
    } catch (const DataError& e) {
      EXPECT_TRUE(contains(e.what(), expected)) << e.what();
    }
  }
  EXPECT_THROW(report::write_report(dir.path, false), DataError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path));  // nothing half-written
}

TEST(ReportErrors, MalformedJsonAndSchemaViolationsNameFileAndKey) {
  TempDir dir;
  const std::string file = (dir.path / "metrics.json").string();
  auto message = [&] {
    try {
      report::read_run_summary(dir.path);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  test::write_text(dir.path / "metrics.json", "{\"scenario\": \"x\",");
  EXPECT_TRUE(contains(message(), file + ": not valid JSON")) << message();

  auto j = run_json("x", mine_like());
  j["methods"]["icp"].erase("diverged");
  write_metrics(dir.path, j);
  EXPECT_EQ(message(), file + ": key 'methods.icp.diverged' is missing (the metrics.json schema of docs/RUN.md)");

  j = run_json("x", mine_like());
  j["methods"]["ndt"]["rpe_10m"]["rot_deg"] = "big";
  write_metrics(dir.path, j);
  EXPECT_EQ(message(), file + ": key 'methods.ndt.rpe_10m.rot_deg' must be a STATS object or null");

  j = run_json("x", mine_like());
  j["seed"] = 1.5;
  write_metrics(dir.path, j);
  EXPECT_EQ(message(), file + ": key 'seed' must be an integer");
}

TEST(ReportHtml, WithoutPlotsIsSelfContainedAndHasARowPerMethod) {
  TempDir dir;
  write_metrics(dir.path, run_json("mine_<short>", mine_like()));
  test::write_text(dir.path / "scenario.resolved.yaml", "name: mine_short\nseed: 7\n");
  report::write_report_html(dir.path);
  const std::string html = read_text(dir.path / "report.html");
  EXPECT_TRUE(contains(html, "<title>raydar: mine_&lt;short&gt;</title>"));  // escaped
  EXPECT_TRUE(contains(html, "<tr class=\"winner\" data-method=\"imu_doppler\"><td>imu_doppler</td>"
                             "<td class=\"num\">0.30</td><td class=\"num\">3.21</td>"))
      << html;
  EXPECT_TRUE(contains(html, "<tr class=\"diverged\" data-method=\"ndt\"><td>ndt</td>"));
  for (const char* id : {"ekf", "icp", "icp_4dof"})
    EXPECT_TRUE(contains(html, std::string("data-method=\"") + id + "\"")) << id;
  EXPECT_TRUE(contains(html, "<li><code>imu_doppler</code> won: final drift 0.30 %"));
  EXPECT_TRUE(contains(html, "<pre>name: mine_short\nseed: 7\n</pre>"));
  EXPECT_FALSE(contains(html, "http"));
  EXPECT_FALSE(contains(html, "<img"));
}

TEST(ReportVerb, NoPlotsWritesSummaryAndHtmlAndMissingMetricsExitsOne) {
  TempDir dir;
  write_metrics(dir.path, run_json("x", mine_like()));
  std::string out = dir.path.string();
  {
    const char* argv[] = {"raydar", "report", out.c_str(), "--no-plots"};
    EXPECT_EQ(cli::run(4, const_cast<char**>(argv)), 0);
  }
  EXPECT_TRUE(std::filesystem::exists(dir.path / "summary.md"));
  EXPECT_TRUE(std::filesystem::exists(dir.path / "report.html"));
  TempDir empty("_empty");
  std::string missing = (empty.path / "nothing").string();
  const char* argv[] = {"raydar", "report", missing.c_str(), "--no-plots"};
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(cli::run(4, const_cast<char**>(argv)), 1);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(contains(err, "raydar: error: " + missing + ": not a directory")) << err;
}

}  // namespace
}  // namespace raydar
