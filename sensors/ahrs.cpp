#include "sensors/ahrs.hpp"

#include <algorithm>
#include <cmath>

#include "sim/so3.hpp"

namespace raydar {

double yaw_of(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

Quat yaw_rotation(double yaw) { return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())); }

double tilt_error(const Quat& q_N_S_estimate, const Quat& q_W_S_truth) {
  const Vec3 up_est = q_N_S_estimate.conjugate() * Vec3::UnitZ();
  const Vec3 up_true = q_W_S_truth.conjugate() * Vec3::UnitZ();
  return std::atan2(up_est.cross(up_true).norm(), up_est.dot(up_true));
}

// ---------------------------------------------------------------------------------------------
// Emulated AHRS: q_N_S = Rz(ψ_err) · q_N_W · Exp(δ_W) · q_W_S, with δ_W the tilt error (horizontal
// rotation vector in W) and ψ_err the heading error.

AhrsEmulator::AhrsEmulator(const AhrsEmulatedConfig& cfg, HeadingOrigin origin, double rate_hz, const Rng& rng)
    : cfg_(cfg), origin_(origin), dt_(1.0 / rate_hz), rng_(rng.child(1)) {
  Rng on = rng.child(0);
  heading_bias_rps_ = (on.uniform() < 0.5 ? -1.0 : 1.0) * cfg.heading_drift_rps;
  lp_alpha_ = -std::expm1(-dt_ / cfg.tilt_accel_time_s);
  arw_step_ = cfg.heading_arw_rad_rts * std::sqrt(dt_);
  if (cfg.tilt_sigma_rad > 0.0)
    for (auto& g : gm_tilt_) g = GaussMarkov(cfg.tilt_sigma_rad, cfg.tilt_time_s, dt_, rng_);
  if (cfg.heading_bias_gm_sigma_rps > 0.0)
    gm_heading_ = GaussMarkov(cfg.heading_bias_gm_sigma_rps, cfg.heading_bias_gm_time_s, dt_, rng_);
}

Quat AhrsEmulator::update(const Quat& q_W_S, const Vec3& f_W) {
  const Vec3 f_h(f_W.x(), f_W.y(), 0.0);
  if (!started_) {
    started_ = true;
    if (origin_ == HeadingOrigin::kStart) q_N_W_ = yaw_rotation(-yaw_of(q_W_S));
    f_h_lp_ = f_h;  // the filter has settled on whatever acceleration it starts in
  } else {
    f_h_lp_ += lp_alpha_ * (f_h - f_h_lp_);
    // Heading: residual bias integrated over the step, plus angle random walk.
    heading_err_ += (heading_bias_rps_ + gm_heading_.value()) * dt_;
    if (arw_step_ > 0.0) heading_err_ += arw_step_ * rng_.normal();
    if (cfg_.heading_bias_gm_sigma_rps > 0.0) gm_heading_.step(rng_);
    if (cfg_.tilt_sigma_rad > 0.0)
      for (auto& g : gm_tilt_) g.step(rng_);
  }
  // A gravity-aided AHRS takes the low-passed specific force as "up": rotating f_W onto +z is a
  // rotation by −atan(|a_h|/g) about ẑ × â_h; the filter follows it with gain k.
  tilt_W_ = Vec3(gm_tilt_[0].value(), gm_tilt_[1].value(), 0.0);
  const double a = f_h_lp_.norm();
  if (cfg_.tilt_accel_gain > 0.0 && a > 1e-12) {
    const double angle = cfg_.tilt_accel_gain * std::atan2(a, kGravity);
    tilt_W_ -= (angle / a) * Vec3::UnitZ().cross(f_h_lp_);
  }
  return (yaw_rotation(heading_err_) * q_N_W_ * so3::exp(tilt_W_) * q_W_S).normalized();
}

// ---------------------------------------------------------------------------------------------
// Mahony explicit complementary filter on SO(3) with the accelerometer as the only vector
// measurement: e = u × v̂ (u measured up, v̂ = R̂ᵀẑ estimated up, both in S),
// ω_c = ω̃ − b̂ + kp·e,  dq = ½ q ⊗ ω_c,  ḃ = −ki·e   (Mahony, Hamel & Pflimlin, IEEE TAC 2008).
// e ⟂ v̂, so the bias along the vertical stays unobserved: heading drifts with the residual bias.

MahonyAhrs::MahonyAhrs(const AhrsFilterConfig& cfg, HeadingOrigin origin, double rate_hz)
    : cfg_(cfg), origin_(origin), dt_(1.0 / rate_hz) {
  if (cfg.accel_lowpass_time_s > 0.0) lp_alpha_ = -std::expm1(-dt_ / cfg.accel_lowpass_time_s);
}

Quat MahonyAhrs::update(const Vec3& gyro, const Vec3& accel, const Quat& q_W_S_truth) {
  if (!started_) {
    started_ = true;
    f_lp_ = accel;
    const double fn = accel.norm();
    // Levelled from the first accelerometer sample; heading 0 or aligned to W.
    Quat q_tilt = Quat::Identity();
    if (fn > 1e-9) q_tilt = Quat::FromTwoVectors(accel / fn, Vec3::UnitZ());
    const double yaw_target = origin_ == HeadingOrigin::kWorld ? yaw_of(q_W_S_truth) : 0.0;
    q_ = (yaw_rotation(yaw_target - yaw_of(q_tilt)) * q_tilt).normalized();
  }
  const bool aligning = t_since_start_ < cfg_.init_time_s;
  if (aligning && cfg_.static_bias_init) {
    // Standstill at the start: the running mean rate is the gyro bias (Xsens "NoRotation" update).
    init_gyro_sum_ += gyro;
    ++init_count_;
    bias_ = init_gyro_sum_ / static_cast<double>(init_count_);
  }

  // Low-pass the specific force in the rotating frame S: carry the old value through this step's
  // rotation, then blend in the new sample. Bumps at 1–2 Hz average out; gravity does not.
  f_lp_ = so3::exp(-(gyro - bias_) * dt_) * f_lp_;
  f_lp_ += lp_alpha_ * (accel - f_lp_);
  const double fn = f_lp_.norm();
  Vec3 e = Vec3::Zero();
  accel_used_ = false;
  if (fn > 1e-9) {
    const Vec3 u = f_lp_ / fn;
    const Vec3 v_hat = q_.conjugate() * Vec3::UnitZ();
    const double angle = std::atan2(u.cross(v_hat).norm(), u.dot(v_hat));
    const bool plausible = std::abs(fn - kGravity) <= cfg_.accel_norm_tolerance_mps2 && angle <= cfg_.accel_rejection_rad;
    // Rejection lasts at most rejection_timeout_s, so a real tilt offset is always recovered.
    accel_used_ = aligning || plausible || rejected_s_ >= cfg_.rejection_timeout_s;
    if (accel_used_) e = u.cross(v_hat);
    rejected_s_ = plausible ? 0.0 : rejected_s_ + dt_;
  }
  const double kp = aligning ? cfg_.init_kp_per_s : cfg_.kp_per_s;
  if (!aligning) bias_ -= cfg_.ki_per_s2 * e * dt_;
  const Vec3 w = gyro - bias_ + kp * e;
  q_ = (q_ * so3::exp(w * dt_)).normalized();
  t_since_start_ += dt_;
  return q_;
}

// ---------------------------------------------------------------------------------------------

Ahrs::Ahrs(const AhrsConfig& cfg, double rate_hz, const Rng& rng) {
  if (cfg.mode == AhrsMode::kEmulated) impl_.emplace<AhrsEmulator>(cfg.emulated, cfg.heading_origin, rate_hz, rng);
  if (cfg.mode == AhrsMode::kFilter) impl_.emplace<MahonyAhrs>(cfg.filter, cfg.heading_origin, rate_hz);
}

Quat Ahrs::update(const Vec3& gyro_rps, const Vec3& accel_mps2, const Quat& q_W_S, const Vec3& f_W) {
  if (auto* e = std::get_if<AhrsEmulator>(&impl_)) return e->update(q_W_S, f_W);
  if (auto* f = std::get_if<MahonyAhrs>(&impl_)) return f->update(gyro_rps, accel_mps2, q_W_S);
  return Quat::Identity();
}

}  // namespace raydar
