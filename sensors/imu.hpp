#pragma once
// The IMU: raw angular rate and specific force of the sensor frame S, sampled from the one truth
// trajectory T_W_B(t), with the errors of sensors/imu_noise.hpp and the AHRS output of
// sensors/ahrs.hpp. docs/IMU.md gives the model and its formulas.
//
// Truth of one sample (t_k = k / rate, window [t_k − Δt/2, t_k + Δt/2]): the interval averages
//   ω̄_S = R_SB · mean(ω_B),
//   f̄_S = R_SB · mean( R_WBᵀ(a_W − g_W) + α_B × r + ω_B × (ω_B × r) ),   r = t_B_S (lever arm),
// which is what a real IMU's anti-alias filter and Δθ/Δv integration deliver. The mean is a 2-point
// Gauss–Legendre rule (exact for cubics) on each piece of the window between spline knots; a_W is
// linear in each piece, so the only quadrature error comes from the rotation's curvature:
// ~|f|·(|ω|Δt)⁴/4320, below 1e-14 m/s² for a vehicle at 400 Hz.
#include <cstdint>
#include <vector>

#include "sensors/ahrs.hpp"
#include "sensors/imu_config.hpp"
#include "sensors/imu_noise.hpp"
#include "sim/measurements.hpp"
#include "sim/trajectory.hpp"

namespace raydar {

// Truth side channel of one sample, for tests and datasets (odometry never reads it).
struct ImuTruth {
  double t_meas = 0.0;
  Vec3 gyro_rps = Vec3::Zero();     // error-free interval average
  Vec3 accel_mps2 = Vec3::Zero();   // error-free interval average
  Vec3 gyro_bias_rps = Vec3::Zero();    // bias in effect for this sample
  Vec3 accel_bias_mps2 = Vec3::Zero();
  Quat q_W_S = Quat::Identity();    // true orientation at t_meas
};

// The error-free truth averages of one window, and the exact state at its centre.
struct ImuWindowTruth {
  Vec3 omega_S = Vec3::Zero();  // mean angular rate, S frame
  Vec3 f_S = Vec3::Zero();      // mean specific force, S frame
};
ImuWindowTruth imu_window_average(const Trajectory& truth_T_W_B, const Iso3& T_B_S, double t_a, double t_b);

class ImuSimulator {
 public:
  // T_B_S: the IMU's mount on the body (lever arm and rotation). Random streams derive from
  // Rng::stream(seed, "imu"). Throws UsageError on an invalid config or a non-rigid T_B_S.
  ImuSimulator(ImuConfig cfg, Iso3 T_B_S, std::uint64_t seed);

  // Appends every sample with t_meas in (last generated, t_end] whose averaging window lies inside
  // the truth's span (later samples wait for a call with a longer truth). Stateful: bias processes
  // and the AHRS carry over, so generating in chunks gives exactly the samples of one call.
  // Throws UsageError if the truth no longer covers the next sample's window start (a gap).
  void generate_until(const Trajectory& truth_T_W_B, double t_end, std::vector<ImuSample>& out,
                      std::vector<ImuTruth>* truth_out = nullptr);

  double rate_hz() const { return cfg_.rate_hz; }
  double period_s() const { return dt_; }
  const ImuConfig& config() const { return cfg_; }
  const Iso3& T_B_S() const { return T_B_S_; }
  // Time of the next sample to be generated (NaN before the first call).
  double next_t_meas() const;

  // Per-run draws and current error states (truth, for tests).
  const TriadErrorModel& gyro_errors() const { return gyro_; }
  const TriadErrorModel& accel_errors() const { return accel_; }
  const Mat3& gyro_g_sensitivity() const { return G_g_; }
  const Ahrs& ahrs() const { return ahrs_; }

 private:
  ImuConfig cfg_;
  Iso3 T_B_S_;
  double dt_;
  bool started_ = false;
  std::int64_t next_k_ = 0;
  TriadErrorModel gyro_, accel_;
  Mat3 G_g_ = Mat3::Zero();
  Rng timing_rng_;
  Ahrs ahrs_;
};

}  // namespace raydar
