#include "sensors/imu_noise.hpp"

#include <algorithm>
#include <cmath>

namespace raydar {

GaussMarkov::GaussMarkov(double sigma, double tau_s, double dt_s, Rng& rng) {
  phi_ = std::exp(-dt_s / tau_s);
  // −expm1(−2Δt/τ) = 1 − φ², accurate when Δt ≪ τ.
  drive_ = sigma * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s));
  x_ = sigma * rng.normal();
}

// Child stream indices of a triad's Rng: fixed, so the draw order is part of the format.
namespace {
enum : std::uint64_t { kTurnOn = 0, kScale = 1, kMisalign = 2, kWhite = 3, kWalk = 4, kGm = 5 };
}

TriadErrorModel::TriadErrorModel(const ImuTriadErrors& cfg, double rate_hz, const Rng& rng)
    : cfg_(cfg), white_rng_(rng.child(kWhite)), walk_rng_(rng.child(kWalk)), gm_rng_(rng.child(kGm)) {
  const double dt = 1.0 / rate_hz;
  white_sigma_ = cfg.noise_density * std::sqrt(rate_hz);
  walk_step_ = cfg.random_walk * std::sqrt(dt);

  Rng on = rng.child(kTurnOn);
  turn_on_ = cfg.turn_on_bias;
  if (cfg.turn_on_bias_sigma > 0.0)
    for (int i = 0; i < 3; ++i) turn_on_[i] += cfg.turn_on_bias_sigma * on.normal();

  if (cfg.scale_factor_sigma_ppm > 0.0) {
    Rng r = rng.child(kScale);
    for (int i = 0; i < 3; ++i) gain_(i, i) += cfg.scale_factor_sigma_ppm * 1e-6 * r.normal();
  }
  if (cfg.misalignment_sigma_rad > 0.0) {
    Rng r = rng.child(kMisalign);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != j) gain_(i, j) = cfg.misalignment_sigma_rad * r.normal();
  }
  gain_is_identity_ = gain_ == Mat3::Identity();

  if (cfg.bias_gm_sigma > 0.0)
    for (auto& g : gm_) g = GaussMarkov(cfg.bias_gm_sigma, cfg.bias_gm_time_s, dt, gm_rng_);
}

Vec3 TriadErrorModel::bias() const {
  return turn_on_ + walk_ + Vec3(gm_[0].value(), gm_[1].value(), gm_[2].value());
}

Vec3 TriadErrorModel::measure(const Vec3& x, const Vec3& extra) {
  Vec3 y = (gain_is_identity_ ? x : Vec3(gain_ * x)) + bias() + extra;
  if (white_sigma_ > 0.0)
    for (int i = 0; i < 3; ++i) y[i] += white_sigma_ * white_rng_.normal();
  if (cfg_.range > 0.0)
    for (int i = 0; i < 3; ++i) y[i] = std::clamp(y[i], -cfg_.range, cfg_.range);
  if (cfg_.quantisation > 0.0) {
    const double q = cfg_.quantisation;
    for (int i = 0; i < 3; ++i) {
      const double u = y[i] + residual_[i];
      y[i] = q * std::nearbyint(u / q);
      residual_[i] = u - y[i];
    }
  }

  if (walk_step_ > 0.0)
    for (int i = 0; i < 3; ++i) walk_[i] += walk_step_ * walk_rng_.normal();
  if (cfg_.bias_gm_sigma > 0.0)
    for (auto& g : gm_) g.step(gm_rng_);
  return y;
}

}  // namespace raydar
