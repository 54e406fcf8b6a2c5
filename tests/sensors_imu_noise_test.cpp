// The stochastic error terms against their definitions: Allan deviation of a static simulation,
// exact Gauss–Markov discretisation, per-run draws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sensors/imu.hpp"
#include "tests/support/imu_drives.hpp"

namespace raydar {
namespace {

// Overlapping Allan variance at cluster size m from the cumulative integral θ (θ[0] = 0,
// θ[i+1] = θ[i] + y[i]·T): AVAR = Σ (θ[k+2m] − 2θ[k+m] + θ[k])² / (2 τ² (n − 2m)), τ = m·T.
double overlapping_avar(const std::vector<double>& theta, std::size_t m, double T) {
  const std::size_t n = theta.size() - 1;
  const double tau = m * T;
  double s = 0.0;
  for (std::size_t k = 0; k + 2 * m <= n; ++k) {
    const double d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
    s += d * d;
  }
  return s / (2.0 * tau * tau * static_cast<double>(n - 2 * m + 1));
}

// Weighted least squares of AVAR(τ) = N²/τ + K²τ/3 (white noise + random walk). The variance of an
// AVAR estimate is ~AVAR²·τ/L (degrees of freedom ∝ clusters), hence weights 1/(τ·AVAR²).
void fit_white_and_walk(const std::vector<double>& taus, const std::vector<double>& avar, double& N, double& K) {
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (std::size_t i = 0; i < taus.size(); ++i) {
    const double w = 1.0 / (taus[i] * avar[i] * avar[i]);
    const double x1 = 1.0 / taus[i], x2 = taus[i] / 3.0;
    a11 += w * x1 * x1, a12 += w * x1 * x2, a22 += w * x2 * x2;
    b1 += w * x1 * avar[i], b2 += w * x2 * avar[i];
  }
  const double det = a11 * a22 - a12 * a12;
  N = std::sqrt((a22 * b1 - a12 * b2) / det);
  K = std::sqrt((a11 * b2 - a12 * b1) / det);
}

TEST(ImuAllan, StaticSimulationRecoversNoiseDensityAndRandomWalkWithinTenPercent) {
  const double rate = 400.0, T = 1.0 / rate, duration = 1000.0;
  const Trajectory tr = test::static_pose(duration, Quat::Identity(), Vec3::Zero(), 10.0);
  ImuConfig cfg;  // ideal defaults, then white noise and random walk only
  cfg.rate_hz = rate;
  cfg.ahrs.mode = AhrsMode::kNone;
  cfg.gyro.noise_density = 1e-3;   // rad/s/√Hz
  // Large walks put the crossover τ = √3·N/K at 0.58 s, so both branches span two decades of τ
  // inside a short run (the test checks the discretisation, not a product).
  cfg.gyro.random_walk = 3e-3;     // rad/s²/√Hz
  cfg.accel.noise_density = 2e-3;  // m/s²/√Hz
  cfg.accel.random_walk = 6e-3;    // m/s³/√Hz
  ImuSimulator imu(cfg, Iso3::Identity(), 2024);
  std::vector<ImuSample> s;
  s.reserve(static_cast<std::size_t>(duration * rate) + 1);
  imu.generate_until(tr, duration, s);

  const Vec3 g_static(0, 0, kGravity);
  std::vector<std::size_t> ms;
  for (double tau = 0.01; tau <= duration / 10.0; tau *= 1.6) ms.push_back(static_cast<std::size_t>(std::llround(tau * rate)));
  std::vector<double> theta(s.size() + 1);
  for (int sensor = 0; sensor < 2; ++sensor) {
    const double N_true = sensor == 0 ? cfg.gyro.noise_density : cfg.accel.noise_density;
    const double K_true = sensor == 0 ? cfg.gyro.random_walk : cfg.accel.random_walk;
    double N_sum = 0, K_sum = 0;
    for (int axis = 0; axis < 3; ++axis) {
      theta[0] = 0.0;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const double y = sensor == 0 ? s[k].gyro_rps[axis] : s[k].accel_mps2[axis] - g_static[axis];
        theta[k + 1] = theta[k] + y * T;
      }
      std::vector<double> taus, av;
      for (std::size_t m : ms) {
        taus.push_back(m * T);
        av.push_back(overlapping_avar(theta, m, T));
      }
      double N, K;
      fit_white_and_walk(taus, av, N, K);
      std::printf("%s axis %d: N = %.4g (true %.4g), K = %.4g (true %.4g)\n", sensor == 0 ? "gyro" : "accel", axis, N,
                  N_true, K, K_true);
      EXPECT_NEAR(N / N_true, 1.0, 0.10);
      EXPECT_NEAR(K / K_true, 1.0, 0.10);
      N_sum += N;
      K_sum += K;
    }
    EXPECT_NEAR(N_sum / 3.0 / N_true, 1.0, 0.02);
    EXPECT_NEAR(K_sum / 3.0 / K_true, 1.0, 0.06);
  }
}

TEST(ImuAllan, WhiteNoiseSampleSigmaIsDensityTimesRootRate) {
  // The same density at 100 Hz and 1 kHz: Allan deviation at τ = 1 s equals the density at both.
  for (double rate : {100.0, 1000.0}) {
    const Trajectory tr = test::static_pose(60.0, Quat::Identity(), Vec3::Zero(), 10.0);
    ImuConfig cfg;
    cfg.rate_hz = rate;
    cfg.ahrs.mode = AhrsMode::kNone;
    cfg.gyro.noise_density = 5e-4;
    ImuSimulator imu(cfg, Iso3::Identity(), 77);
    std::vector<ImuSample> s;
    imu.generate_until(tr, 60.0, s);
    double s2 = 0;
    for (const auto& x : s) s2 += x.gyro_rps.squaredNorm();
    const double sigma = std::sqrt(s2 / (3.0 * s.size()));
    EXPECT_NEAR(sigma / (5e-4 * std::sqrt(rate)), 1.0, 0.02) << "rate " << rate;
    std::vector<double> theta(s.size() + 1, 0.0);
    for (std::size_t k = 0; k < s.size(); ++k) theta[k + 1] = theta[k] + s[k].gyro_rps.x() / rate;
    EXPECT_NEAR(std::sqrt(overlapping_avar(theta, static_cast<std::size_t>(rate), 1.0 / rate)) / 5e-4, 1.0, 0.15)
        << "rate " << rate;
  }
}

TEST(GaussMarkov, SteadyStateSigmaAndCorrelationDoNotDependOnRate) {
  const double sigma = 2.0, tau = 0.5, duration = 2000.0, lag_s = 0.4;  // lag: a multiple of every dt
  for (double dt : {0.2, 0.01, 0.0005}) {
    Rng rng(123);
    GaussMarkov gm(sigma, tau, dt, rng);
    const std::size_t n = static_cast<std::size_t>(duration / dt), lag = static_cast<std::size_t>(std::llround(lag_s / dt));
    std::vector<double> x(n);
    for (auto& v : x) v = gm.step(rng);
    double s2 = 0, c = 0;
    for (std::size_t k = 0; k < n; ++k) s2 += x[k] * x[k];
    for (std::size_t k = 0; k + lag < n; ++k) c += x[k] * x[k + lag];
    const double var = s2 / n, corr = c / (n - lag) / var;
    EXPECT_NEAR(std::sqrt(var) / sigma, 1.0, 0.04) << "dt " << dt;
    EXPECT_NEAR(corr, std::exp(-lag_s / tau), 0.03) << "dt " << dt;
  }
}

TEST(GaussMarkov, ImuBiasTermHasConfiguredSigmaAtLowAndHighRate) {
  for (double rate : {10.0, 400.0}) {
    const double duration = 600.0;
    const Trajectory tr = test::static_pose(duration, Quat::Identity(), Vec3::Zero(), 10.0);
    ImuConfig cfg;
    cfg.rate_hz = rate;
    cfg.ahrs.mode = AhrsMode::kNone;
    cfg.gyro.bias_gm_sigma = 1e-3;
    cfg.gyro.bias_gm_time_s = 0.5;
    ImuSimulator imu(cfg, Iso3::Identity(), 31);
    std::vector<ImuSample> s;
    imu.generate_until(tr, duration, s);
    double s2 = 0;
    for (const auto& x : s) s2 += x.gyro_rps.squaredNorm();
    EXPECT_NEAR(std::sqrt(s2 / (3.0 * s.size())) / 1e-3, 1.0, 0.05) << "rate " << rate;
  }
}

TEST(ImuTurnOn, PerRunDrawsHaveConfiguredSigmaAcrossSeeds) {
  ImuTriadErrors e;
  e.turn_on_bias_sigma = 0.02;
  e.scale_factor_sigma_ppm = 1000;
  e.misalignment_sigma_rad = 1e-3;
  double b2 = 0, s2 = 0, m2 = 0;
  const int runs = 3000;
  for (int seed = 0; seed < runs; ++seed) {
    const TriadErrorModel m(e, 400.0, Rng::stream(seed, "imu"));
    b2 += m.turn_on_bias().squaredNorm();
    const Mat3 M = m.gain() - Mat3::Identity();
    s2 += M.diagonal().squaredNorm();
    m2 += M.squaredNorm() - M.diagonal().squaredNorm();
    EXPECT_EQ(m.bias(), m.turn_on_bias());  // nothing else is switched on
  }
  EXPECT_NEAR(std::sqrt(b2 / (3.0 * runs)) / 0.02, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(s2 / (3.0 * runs)) / 1e-3, 1.0, 0.03);
  EXPECT_NEAR(std::sqrt(m2 / (6.0 * runs)) / 1e-3, 1.0, 0.03);
}

}  // namespace
}  // namespace raydar
