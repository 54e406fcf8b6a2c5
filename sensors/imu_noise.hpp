#pragma once
// Stochastic error processes of an inertial sensor triad, discretised exactly for the sample period.
//
//   white noise   n[k] = σ_n·√f·w            (Kalibr: density σ_n in u/√Hz, f = rate; the sample is
//                                             an interval average, so its σ is σ_n/√Δt)
//   random walk   b[k+1] = b[k] + σ_b·√Δt·w  (Kalibr: σ_b in u/s/√Hz)
//   Gauss–Markov  b[k+1] = φ·b[k] + σ·√(1−φ²)·w,  φ = e^(−Δt/τ)   (exact: the steady-state σ and the
//                                             autocorrelation e^(−|lag|/τ) do not depend on Δt)
//   quantisation  y = q·round((u + r)/q), r ← u + r − y   (residual carried: no drift from rounding)
#include "sensors/imu_config.hpp"
#include "sim/rng.hpp"
#include "sim/types.hpp"

namespace raydar {

// Scalar first-order Gauss–Markov process, started in its stationary distribution.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double sigma, double tau_s, double dt_s, Rng& rng);
  double value() const { return x_; }
  double step(Rng& rng) {
    x_ = phi_ * x_ + drive_ * rng.normal();
    return x_;
  }

 private:
  double phi_ = 0.0, drive_ = 0.0, x_ = 0.0;
};

// Per-axis error model of one triad (gyro or accelerometer), per Groves: y = (I+M)x + b + n,
// then saturation and quantisation. Its random streams are separate per term, so switching one
// term off never changes the numbers of another.
class TriadErrorModel {
 public:
  TriadErrorModel() = default;
  // `rng` is this triad's stream; terms draw from its children.
  TriadErrorModel(const ImuTriadErrors& cfg, double rate_hz, const Rng& rng);

  // Turns the true interval-average x into a measurement; `extra` is added before saturation
  // (g-sensitivity for the gyro). Steps the bias processes by one sample afterwards.
  Vec3 measure(const Vec3& x, const Vec3& extra);

  // Bias in effect for the next measurement (turn-on + random walk + Gauss–Markov).
  Vec3 bias() const;
  const Vec3& turn_on_bias() const { return turn_on_; }
  // I + M (scale factor on the diagonal, cross-coupling off it).
  const Mat3& gain() const { return gain_; }

 private:
  ImuTriadErrors cfg_;
  Mat3 gain_ = Mat3::Identity();
  bool gain_is_identity_ = true;
  Vec3 turn_on_ = Vec3::Zero();
  Vec3 walk_ = Vec3::Zero();
  GaussMarkov gm_[3];
  Vec3 residual_ = Vec3::Zero();
  double white_sigma_ = 0.0;  // per sample
  double walk_step_ = 0.0;    // per sample
  Rng white_rng_, walk_rng_, gm_rng_;
};

}  // namespace raydar
