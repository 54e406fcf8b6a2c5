// The heading budget (sensors/imu_heading_budget.hpp) against the simulated gyro: for each error
// term alone, and for the Xsens MTi-30 preset's gyro with all its terms, the spread over many seeds
// of the heading integrated from (ω_measured − standstill mean) matches the closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sensors/imu_heading_budget.hpp"
#include "sensors/imu_noise.hpp"
#include "tests/support/imu_drives.hpp"

namespace raydar {
namespace {

constexpr double kRate = 100.0, kStill = 10.0, kDrive = 200.0;
constexpr double kTurn = 2.0 * M_PI;  // one full turn, at a constant rate over the drive
constexpr int kSeeds = 1000;

// The heading error after the drive, per seed: the z rate's standstill mean taken as the bias, then
// ∫(ω_measured − b̂ − ω_true) dt while turning at turn / drive_s.
double rms_heading_error(const ImuTriadErrors& e, double still_s = kStill, double drive_s = kDrive, double turn = kTurn) {
  const double dt = 1.0 / kRate, w = turn / drive_s;
  const int n0 = static_cast<int>(still_s * kRate), n = static_cast<int>(drive_s * kRate);
  double sum2 = 0.0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    TriadErrorModel m(e, kRate, Rng::stream(static_cast<std::uint64_t>(seed), "heading_budget"));
    double mean = 0.0;
    for (int k = 0; k < n0; ++k) mean += m.measure(Vec3::Zero(), Vec3::Zero()).z() / n0;
    double psi = 0.0;
    for (int k = 0; k < n; ++k) psi += (m.measure(Vec3(0, 0, w), Vec3::Zero()).z() - mean - w) * dt;
    sum2 += psi * psi;
  }
  return std::sqrt(sum2 / kSeeds);
}

// The sample RMS of 1000 zero-mean normal draws is within ±2.2 % (1σ) of the true σ; ±8 % is 3.6σ.
void expect_budget(const ImuTriadErrors& e, const char* what) {
  const double predicted = heading_budget(e, kStill, kDrive, kTurn).total_rad();
  ASSERT_GT(predicted, 0.0) << what;
  const double ratio = rms_heading_error(e) / predicted;
  std::printf("%s: predicted %.4g rad, simulated / predicted %.3f\n", what, predicted, ratio);
  EXPECT_NEAR(ratio, 1.0, 0.08) << what << ": predicted " << predicted << " rad";
}

TEST(HeadingBudget, EachTermMatchesTheSimulatedGyroOverManySeeds) {
  ImuTriadErrors white;
  white.noise_density = 1e-3;
  expect_budget(white, "white noise (drive + standstill mean)");
  ImuTriadErrors walk;
  walk.random_walk = 2e-5;
  expect_budget(walk, "bias random walk");
  for (double tau : {5.0, 100.0, 2000.0}) {  // shorter than the standstill, between, longer than the drive
    ImuTriadErrors gm;
    gm.bias_gm_sigma = 1e-4;
    gm.bias_gm_time_s = tau;
    expect_budget(gm, ("Gauss-Markov bias, tau " + std::to_string(tau) + " s").c_str());
  }
  ImuTriadErrors scale;
  scale.scale_factor_sigma_ppm = 2000;
  expect_budget(scale, "scale factor");
}

ImuTriadErrors xsens_gyro() {
  return test::preset_config("xsens_mti30").gyro;
}

// The preset the study's rig carries, read from its file: its turn-on bias (0.2 °/s) is removed by
// the standstill mean, the rest adds up as the budget says.
TEST(HeadingBudget, TheXsensPresetsGyroMatchesItsBudget) {
  const ImuTriadErrors e = xsens_gyro();
  ASSERT_GT(e.turn_on_bias_sigma, 1e-3);
  expect_budget(e, "xsens_mti30 gyro");
}

// The full mine as the EKFs see it (docs/ODOMETRY_DOPPLER.md §5): a 10 s initialisation window
// (init_duration_s) and ~816 s of heading integration after it (seed 1 drives 826 s). The budget's
// terms are printed for the docs; the simulated gyro agrees with their sum.
TEST(HeadingBudget, TheFullMineBudgetOfTheXsensGyroHoldsOverItsWholeDrive) {
  const ImuTriadErrors e = xsens_gyro();
  const double still = 10.0, drive = 816.0;
  const HeadingBudget b = heading_budget(e, still, drive, 0.0);
  const double deg = 180.0 / M_PI;
  std::printf("full mine (T0 %.0f s, T %.0f s): white %.2f°, initial bias %.2f°, random walk %.2f°, Gauss-Markov %.2f°, "
              "total %.2f° (1σ); scale factor %.3f° per full net turn\n",
              still, drive, deg * b.white_noise_rad, deg * b.initial_bias_rad, deg * b.bias_random_walk_rad,
              deg * b.bias_gm_rad, deg * b.total_rad(), deg * heading_budget(e, still, drive, 2 * M_PI).scale_factor_rad);
  const double ratio = rms_heading_error(e, still, drive, 0.0) / b.total_rad();
  std::printf("  simulated / predicted %.3f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.08);
}

}  // namespace
}  // namespace raydar
