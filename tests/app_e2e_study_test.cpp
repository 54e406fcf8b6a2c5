// The study's findings on the short scenarios with fixed seeds (docs/RESULTS.md has the numbers and
// the full-length runs): lag compensation in the mine, scan matching in the car park.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/support/e2e_runs.hpp"

using namespace raydar;
using namespace raydar::e2e;

namespace {
const std::vector<std::string> kAllMethods = {"imu_doppler", "ekf", "ekf_dampened", "ekf_lagcomp", "icp",
                                              "icp_4dof", "apdgicp", "apdgicp_imu_prior", "ndt"};
}  // namespace

TEST(StudyMine, LagCompensationKeepsTheZeroLatencyAccuracyTheArrivalFilterLoses) {
  // The same drive and scans with and without the Hugin's 0.1 s latency (no trigger). At zero
  // latency a scan arrives when it is measured: ekf and ekf_lagcomp are then the same filter. At
  // 0.1 s, ekf fuses each scan as if measured on arrival and loses accuracy; ekf_lagcomp fuses it at
  // its measurement time and keeps the zero-latency APE. How much ekf loses varies with the seed
  // (1.1–6.5× over seeds 1–5, docs/RESULTS.md; 2.6× on seed 1): the bound is 1.5×.
  // The shipped mine_short run has the Hugin's latency; the zero-latency run is made here.
  const fs::path out0 = scratch("study_mine_no_latency"), out1 = shared_run("mine_short");
  run_scenario(request("mine_short.yaml", out0, {"radar.latency_s=0", "methods=[ekf,ekf_lagcomp]"}));
  const auto m0 = read_json(out0 / "metrics.json"), m1 = read_json(out1 / "metrics.json");
  auto ape = [](const auto& m, const char* id) { return m["methods"][id]["ape_trans_m"]["rmse"].template get<double>(); };
  const double ape0 = ape(m0, "ekf");
  EXPECT_NEAR(ape(m0, "ekf_lagcomp"), ape0, 0.02 * ape0 + 1e-3);
  EXPECT_NEAR(metric(m0, "ekf_lagcomp", "final_drift_pct"), metric(m0, "ekf", "final_drift_pct"), 0.02);
  EXPECT_NEAR(ape(m1, "ekf_lagcomp"), ape0, 0.1 * ape0) << "lag compensation keeps the zero-latency APE";
  EXPECT_GT(ape(m1, "ekf"), 1.5 * ape0) << "the arrival-time filter pays for the latency";
}

TEST(StudyCarpark, ScanToSubmapIcpBeatsImuDopplerInRpeRotationWithTheEagle) {
  // The study: on the Oculii Eagle's dense scans in the car park, scan matching did well and beat
  // IMU+Doppler in relative rotation (the VectorNav's heading drift is what IMU+Doppler integrates).
  const fs::path out = shared_run("carpark_short");
  const auto m = read_json(out / "metrics.json");
  for (const char* rpe : {"rpe_1m", "rpe_10m"}) {
    const double icp = m["methods"]["icp"][rpe]["rot_deg"]["median"].get<double>();
    const double imu_doppler = m["methods"]["imu_doppler"][rpe]["rot_deg"]["median"].get<double>();
    EXPECT_LT(icp, imu_doppler) << rpe;
  }
  for (const auto& id : kAllMethods) EXPECT_FALSE(m["methods"][id]["diverged"].get<bool>()) << id;
}

TEST(StudyCarpark, IdealEagleScansGiveEveryMethodUnderTwoPercentDrift) {
  // The Eagle's geometry with every radar error switched off (the IMU stays the VN-100): each
  // method's drift is then its own, not the sensor's. The issue asks for < 2 % from every method.
  // The APDGICP methods need the radar covariance folded into the PLANE disc by its normal
  // variance (RadarCovarianceModel::Fusion::NormalScaled): added to the disc instead, it biased
  // every keyframe's roll and pitch and gave 2.1 % / 2.8 % (apdgicp / apdgicp_imu_prior) against
  // 0.7 % / 1.5 % now (docs/ODOMETRY_SCAN_MATCHING.md).
  const fs::path out = scratch("study_carpark_ideal");
  std::vector<std::string> sets;
  for (const char* k : {"range_noise", "angle_noise", "doppler_noise", "snr_noise", "clutter", "ghosts", "sidelobes"})
    sets.push_back(std::string("radar.") + k + "=false");
  sets.push_back("radar.latency_s=0");
  sets.push_back("radar.stamp_jitter_sigma_s=0");
  run_scenario(request("carpark_short.yaml", out, sets));
  const auto m = read_json(out / "metrics.json");
  for (const auto& id : kAllMethods) {
    EXPECT_FALSE(m["methods"][id]["diverged"].get<bool>()) << id;
    EXPECT_LT(metric(m, id, "final_drift_pct"), 2.0) << id;
  }
}
