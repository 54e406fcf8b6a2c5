#include "odometry/ekf.hpp"

#include <algorithm>
#include <cmath>

#include "sim/so3.hpp"

namespace raydar {
namespace {

constexpr int kP = 0, kV = 3, kTh = 6, kBa = 9, kBg = 12;  // error-state blocks

using so3::hat;

void inject(NavState& x, const Vec15& dx) {
  x.p_W += dx.segment<3>(kP);
  x.v_W += dx.segment<3>(kV);
  x.q_W_S = (so3::exp(dx.segment<3>(kTh)) * x.q_W_S).normalized();  // R = Exp(δθ) R̂
  x.b_a += dx.segment<3>(kBa);
  x.b_g += dx.segment<3>(kBg);
}

ImuSample interpolate(const ImuSample& a, const ImuSample& b, double t) {
  const double u = (t - a.stamp) / (b.stamp - a.stamp);
  ImuSample s = a;
  s.stamp = t;
  s.t_meas = t;
  s.gyro_rps = (1.0 - u) * a.gyro_rps + u * b.gyro_rps;
  s.accel_mps2 = (1.0 - u) * a.accel_mps2 + u * b.accel_mps2;
  if (a.has_orientation && b.has_orientation) s.q_N_S = a.q_N_S.slerp(u, b.q_N_S);
  return s;
}

void symmetrize(Mat15& P) { P = 0.5 * (P + P.transpose()).eval(); }

bool finite_state(const NavState& x) {
  return x.p_W.allFinite() && x.v_W.allFinite() && x.q_W_S.coeffs().allFinite() && x.b_a.allFinite() &&
         x.b_g.allFinite();
}

}  // namespace

const char* to_string(EkfTiming t) {
  switch (t) {
    case EkfTiming::kArrival: return "arrival";
    case EkfTiming::kStamp: return "stamp";
    case EkfTiming::kLagComp: return "lagcomp";
  }
  return "?";
}

double chi2_3dof_quantile(double p) {
  // CDF of χ²(3): erf(√(x/2)) − √(2x/π) e^{−x/2}; bisection is plenty for a one-off gate.
  auto cdf = [](double x) { return std::erf(std::sqrt(0.5 * x)) - std::sqrt(2.0 * x / kPi) * std::exp(-0.5 * x); };
  double lo = 0.0, hi = 400.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void ekf_propagate(NavState& x, Mat15& P, const ImuSample& a, const ImuSample& b, const EkfConfig& cfg,
                   double gravity_mps2, Mat15* Phi_out) {
  const double dt = b.stamp - a.stamp;
  if (!(dt > 0.0)) {
    if (Phi_out) Phi_out->setIdentity();
    return;
  }
  const Vec3 g(0.0, 0.0, -gravity_mps2);
  // Nominal strapdown: rate constant at the mean of the two samples over the step; specific force
  // linear in time between them, rotated at each end (exact for linearly varying acceleration).
  const Vec3 w = 0.5 * (a.gyro_rps + b.gyro_rps) - x.b_g;
  const Mat3 R_a = x.q_W_S.toRotationMatrix();
  const Quat q_b = (x.q_W_S * so3::exp(w * dt)).normalized();
  const Mat3 R_b = q_b.toRotationMatrix();
  const Vec3 acc_a = R_a * (a.accel_mps2 - x.b_a);
  const Vec3 acc_b = R_b * (b.accel_mps2 - x.b_a);
  x.p_W += x.v_W * dt + (acc_a / 3.0 + acc_b / 6.0) * dt * dt + 0.5 * g * dt * dt;
  x.v_W += 0.5 * (acc_a + acc_b) * dt + g * dt;
  x.q_W_S = q_b;
  x.t = b.stamp;

  // Error dynamics (world-frame attitude error): δṗ = δv, δv̇ = −[R a]× δθ − R δb_a, δθ̇ = −R δb_g.
  // Φ = exp(F dt) to the terms that F's nilpotent structure produces (dt³ at most).
  const Mat3 Rm = R_a * so3::exp(0.5 * w * dt).toRotationMatrix();  // mid-step attitude
  const Mat3 A = hat(0.5 * (acc_a + acc_b));
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Mat15 Phi = Mat15::Identity();
  Phi.block<3, 3>(kP, kV) = Mat3::Identity() * dt;
  Phi.block<3, 3>(kP, kTh) = -0.5 * A * dt2;
  Phi.block<3, 3>(kP, kBa) = -0.5 * Rm * dt2;
  Phi.block<3, 3>(kP, kBg) = (1.0 / 6.0) * A * Rm * dt3;
  Phi.block<3, 3>(kV, kTh) = -A * dt;
  Phi.block<3, 3>(kV, kBa) = -Rm * dt;
  Phi.block<3, 3>(kV, kBg) = 0.5 * A * Rm * dt2;
  Phi.block<3, 3>(kTh, kBg) = -Rm * dt;

  // Q_d for white accelerometer/gyro noise and bias random walks: σ²·dt (velocity and attitude),
  // with the position terms of integrated white acceleration noise.
  const double sa2 = cfg.accel_noise_density * cfg.accel_noise_density;
  const double sg = cfg.gyro_noise_density_deg * kDeg;
  const double sba = cfg.accel_bias_random_walk;
  const double sbg = cfg.gyro_bias_random_walk_deg * kDeg;
  Mat15 Pn = Phi * P * Phi.transpose();
  for (int i = 0; i < 3; ++i) {
    Pn(kP + i, kP + i) += sa2 * dt3 / 3.0;
    Pn(kP + i, kV + i) += sa2 * dt2 / 2.0;
    Pn(kV + i, kP + i) += sa2 * dt2 / 2.0;
    Pn(kV + i, kV + i) += sa2 * dt;
    Pn(kTh + i, kTh + i) += sg * sg * dt;
    Pn(kBa + i, kBa + i) += sba * sba * dt;
    Pn(kBg + i, kBg + i) += sbg * sbg * dt;
  }
  P = Pn;
  symmetrize(P);
  if (Phi_out) *Phi_out = Phi;
}

RadarVelocityPrediction predict_radar_velocity(const NavState& x, const Vec3& gyro_S, const Iso3& T_S_R, bool use_gyro) {
  RadarVelocityPrediction out;
  const Mat3 R_W_S = x.q_W_S.toRotationMatrix();
  const Mat3 R_R_S = T_S_R.linear().transpose();
  const Vec3 t_S_R = T_S_R.translation();
  const Vec3 w = use_gyro ? Vec3(gyro_S - x.b_g) : Vec3::Zero();
  const Vec3 v_S = R_W_S.transpose() * x.v_W;
  out.v_R = R_R_S * (v_S + w.cross(t_S_R));
  const Mat3 RR = R_R_S * R_W_S.transpose();
  out.H.block<3, 3>(0, kV) = RR;
  // R = Exp(δθ) R̂ ⇒ Rᵀv ≈ R̂ᵀ(v + [v]× δθ).
  out.H.block<3, 3>(0, kTh) = RR * hat(x.v_W);
  // ω = ω_m − b̂_g − δb_g ⇒ −δb_g × t = [t]× δb_g: the sign ekf-rio gets wrong (reference §2.3).
  if (use_gyro) out.H.block<3, 3>(0, kBg) = R_R_S * hat(t_S_R);
  return out;
}

RadarInertialEkf::RadarInertialEkf(EkfConfig cfg, std::uint64_t seed)
    : cfg_(std::move(cfg)), rng_(Rng::stream(seed, cfg_.id + ".ego_velocity")) {
  if (cfg_.outlier_percentile > 0.0) gate_ = chi2_3dof_quantile(1.0 - cfg_.outlier_percentile);
}

void RadarInertialEkf::set_calibration(const Calibration& calib) {
  calib_ = calib;
  T_S_R_ = calib.T_B_imu.inverse() * calib.T_B_radar;
  T_S_B_ = calib.T_B_imu.inverse();
}

bool RadarInertialEkf::diverged() const {
  return initialized_ && (!finite_state(x_) || !P_.allFinite() || x_.v_W.norm() > cfg_.divergence_speed_mps);
}

void RadarInertialEkf::initialize(double t_end) {
  // Average only the samples up to the end of the standstill; the rest are propagated after.
  std::size_t used = 0;
  while (used < init_samples_.size() && init_samples_[used].stamp <= t_end) ++used;
  used = std::max<std::size_t>(used, std::min<std::size_t>(2, init_samples_.size()));
  Vec3 f = Vec3::Zero(), w = Vec3::Zero();
  for (std::size_t i = 0; i < used; ++i) {
    f += init_samples_[i].accel_mps2;
    w += init_samples_[i].gyro_rps;
  }
  const double n = static_cast<double>(used);
  f /= n;
  w /= n;
  // At rest the accelerometer reads f = R_W_Sᵀ (0, 0, g): with R = Rz(ψ) Ry(θ) Rx(φ) that is
  // g·(−sin θ, cos θ sin φ, cos θ cos φ) (ENU form of ekf-rio's NED init, §2.5).
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  const Mat3 R_rp = (Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
  const Mat3 R_S_B = T_S_B_.linear();
  const Vec3 fwd = R_rp * R_S_B * Vec3::UnitX();
  double heading = cfg_.yaw_0_deg * kDeg;
  const ImuSample last = init_samples_[used - 1];
  if (cfg_.init_yaw_from_ahrs && last.has_orientation) {
    const Vec3 d = last.q_N_S.toRotationMatrix() * R_S_B * Vec3::UnitX();
    heading = std::atan2(d.y(), d.x());
  }
  const double psi = heading - std::atan2(fwd.y(), fwd.x());
  const Mat3 R_W_S = Eigen::AngleAxisd(psi, Vec3::UnitZ()).toRotationMatrix() * R_rp;

  x_ = NavState{};
  x_.t = last.stamp;
  x_.q_W_S = Quat(R_W_S).normalized();
  x_.p_W = -(R_W_S * T_S_B_.translation());  // the body origin starts at the world origin
  x_.b_g = cfg_.calibrate_gyro_bias ? w : Vec3::Zero();

  P_.setZero();
  const double srp = cfg_.sigma0_roll_pitch_deg * kDeg, syaw = cfg_.sigma0_yaw_deg * kDeg;
  const double sbg = cfg_.sigma0_gyro_bias_deg * kDeg;
  for (int i = 0; i < 3; ++i) {
    P_(kP + i, kP + i) = cfg_.sigma0_p_m * cfg_.sigma0_p_m;
    P_(kV + i, kV + i) = cfg_.sigma0_v_mps * cfg_.sigma0_v_mps;
    P_(kTh + i, kTh + i) = i < 2 ? srp * srp : syaw * syaw;
    P_(kBa + i, kBa + i) = cfg_.sigma0_accel_bias_mps2 * cfg_.sigma0_accel_bias_mps2;
    P_(kBg + i, kBg + i) = sbg * sbg;
  }
  initialized_ = true;
  have_last_ = true;
  last_imu_ = last;
  history_.clear();
  if (cfg_.timing != EkfTiming::kArrival) history_.push_back(Entry{last_imu_, x_, P_, Mat15::Identity()});
  std::vector<ImuSample> rest(init_samples_.begin() + static_cast<std::ptrdiff_t>(used), init_samples_.end());
  init_samples_.clear();
  init_samples_.shrink_to_fit();
  for (const ImuSample& s : rest) add_imu(s);
}

void RadarInertialEkf::add_imu(const ImuSample& s) {
  if (!initialized_) {
    if (!init_samples_.empty() && !(s.stamp > init_samples_.back().stamp)) return;
    init_samples_.push_back(s);
    if (s.stamp - init_samples_.front().stamp >= cfg_.init_duration_s) initialize(s.stamp);
    return;
  }
  if (!(s.stamp > last_imu_.stamp)) return;  // duplicate or out of order
  Mat15 Phi;
  ekf_propagate(x_, P_, last_imu_, s, cfg_, cfg_.gravity_mps2, &Phi);
  last_imu_ = s;
  if (cfg_.timing != EkfTiming::kArrival) {
    history_.push_back(Entry{s, x_, P_, Phi});
    while (history_.size() > 2 && history_.front().x.t < s.stamp - cfg_.history_s) history_.pop_front();
  }
}

Mat3 RadarInertialEkf::measurement_covariance(const EgoVelocityResult& ev) const {
  Mat3 R = cfg_.full_measurement_covariance ? ev.P_R : Mat3(ev.P_R.diagonal().asDiagonal());
  return R * (cfg_.measurement_sigma_scale * cfg_.measurement_sigma_scale);
}

bool RadarInertialEkf::gate_and_count(double gamma, bool* forced) {
  *forced = false;
  if (cfg_.outlier_percentile <= 0.0 || gamma <= gate_) {
    consecutive_rejections_ = 0;
    return true;
  }
  if (consecutive_rejections_ >= cfg_.max_consecutive_rejections) {
    // A long streak of rejections means the filter, not the radar, is wrong: re-acquire.
    consecutive_rejections_ = 0;
    ++stats_.forced;
    *forced = true;
    return true;
  }
  ++consecutive_rejections_;
  ++stats_.rejected;
  return false;
}

bool RadarInertialEkf::update(NavState& x, Mat15& P, const Vec3& gyro_S, const EgoVelocityResult& ev, bool* forced) {
  const RadarVelocityPrediction pr = predict_radar_velocity(x, gyro_S, T_S_R_, cfg_.lever_arm_uses_gyro);
  const Vec3 r = ev.v_R - pr.v_R;
  const Mat3 R = measurement_covariance(ev);
  const Eigen::Matrix<double, 3, 15>& H = pr.H;
  Mat3 S = H * P * H.transpose() + R;
  const double gamma = r.dot(S.ldlt().solve(r));
  if (!gate_and_count(gamma, forced)) return false;
  if (*forced) {
    // Open the velocity uncertainty to the size of the residual so the re-acquiring update lands.
    P.block<3, 3>(kV, kV) += Mat3::Identity() * r.squaredNorm();
    S = H * P * H.transpose() + R;
  }
  const Eigen::Matrix<double, 15, 3> K = P * H.transpose() * S.inverse();
  const Vec15 dx = K * r;
  const Mat15 IKH = Mat15::Identity() - K * H;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();  // Joseph form
  symmetrize(P);
  inject(x, dx);
  return true;
}

void RadarInertialEkf::fuse_now(const EgoVelocityResult& ev) {
  bool forced = false;
  if (update(x_, P_, last_imu_.gyro_rps, ev, &forced)) ++stats_.accepted;
  if (!history_.empty()) {
    history_.back().x = x_;
    history_.back().P = P_;
  }
}

bool RadarInertialEkf::fuse_at(double tau, const EgoVelocityResult& ev) {
  if (history_.empty() || tau >= history_.back().x.t) {
    fuse_now(ev);
    return true;
  }
  if (tau < history_.front().x.t) {
    ++stats_.beyond_history;
    fuse_now(ev);
    return true;
  }
  // j: the last entry at or before τ.
  auto it = std::upper_bound(history_.begin(), history_.end(), tau, [](double t, const Entry& e) { return t < e.x.t; });
  const std::size_t j = static_cast<std::size_t>(it - history_.begin()) - 1;
  const Entry& ej = history_[j];
  const Entry& ej1 = history_[j + 1];
  const ImuSample s_tau = tau > ej.x.t ? interpolate(ej.imu, ej1.imu, tau) : ej.imu;
  NavState x_tau = ej.x;
  Mat15 P_tau = ej.P;
  Mat15 Phi_j_tau = Mat15::Identity();
  if (tau > ej.x.t) ekf_propagate(x_tau, P_tau, ej.imu, s_tau, cfg_, cfg_.gravity_mps2, &Phi_j_tau);

  bool forced = false;
  if (cfg_.timing == EkfTiming::kStamp) {
    // Stochastic cloning, with a clone at every history entry: a measurement of the state at τ
    // corrects each later entry i by K_i = Φ(i, τ) P_τ Hᵀ S⁻¹ and P_i −= K_i S K_iᵀ. Because scans
    // come in stamp order, later process noise is independent of every fused scan, so the relation
    // Cov(x_i, x_τ) = Φ(i, τ) P_τ stays exact after such updates (linear transfer, no re-linearisation).
    const RadarVelocityPrediction pr = predict_radar_velocity(x_tau, s_tau.gyro_rps, T_S_R_, cfg_.lever_arm_uses_gyro);
    const Vec3 r = ev.v_R - pr.v_R;
    const Mat3 R = measurement_covariance(ev);
    Mat3 S = pr.H * P_tau * pr.H.transpose() + R;
    const double gamma = r.dot(S.ldlt().solve(r));
    if (!gate_and_count(gamma, &forced)) return false;
    if (forced) S += Mat3::Identity() * r.squaredNorm();
    const Mat3 S_inv = S.inverse();
    const Eigen::Matrix<double, 15, 3> PHt = P_tau * pr.H.transpose();
    auto correct = [&](NavState& x, Mat15& P, const Mat15& Phi_i_tau) {
      const Eigen::Matrix<double, 15, 3> C = Phi_i_tau * PHt;  // Cov(x_i, x_τ) Hᵀ
      const Eigen::Matrix<double, 15, 3> K = C * S_inv;
      inject(x, K * r);
      P -= K * C.transpose();
      symmetrize(P);
    };
    // The clone itself becomes a history entry, so later scans between τ and t_{j+1} find it.
    NavState x_c = x_tau;
    Mat15 P_c = P_tau;
    correct(x_c, P_c, Mat15::Identity());
    ImuSample s_c = s_tau;
    Mat15 Phi_i_tau = Mat15::Identity();
    {
      NavState xp = x_tau;
      Mat15 Pp = P_tau;
      ekf_propagate(xp, Pp, s_tau, ej1.imu, cfg_, cfg_.gravity_mps2, &Phi_i_tau);  // Φ(t_{j+1}, τ)
    }
    for (std::size_t i = j + 1; i < history_.size(); ++i) {
      if (i > j + 1) Phi_i_tau = (history_[i].Phi * Phi_i_tau).eval();
      correct(history_[i].x, history_[i].P, Phi_i_tau);
    }
    if (tau > ej.x.t) {
      history_.insert(history_.begin() + static_cast<std::ptrdiff_t>(j + 1), Entry{s_c, x_c, P_c, Phi_j_tau});
      // The next entry's Φ now starts at τ.
      NavState xp = x_tau;
      Mat15 Pp = P_tau;
      ekf_propagate(xp, Pp, s_tau, history_[j + 2].imu, cfg_, cfg_.gravity_mps2, &history_[j + 2].Phi);
    } else {
      history_[j].x = x_c;
      history_[j].P = P_c;
    }
    x_ = history_.back().x;
    P_ = history_.back().P;
    ++stats_.accepted;
    return true;
  }

  // lagcomp: update at τ, keep the corrected state as a history entry, re-propagate to now.
  if (!update(x_tau, P_tau, s_tau.gyro_rps, ev, &forced)) return false;
  ++stats_.accepted;
  std::size_t first = j + 1;
  if (tau > ej.x.t) {
    history_.insert(history_.begin() + static_cast<std::ptrdiff_t>(j + 1), Entry{s_tau, x_tau, P_tau, Phi_j_tau});
    first = j + 2;
  } else {
    history_[j].x = x_tau;
    history_[j].P = P_tau;
  }
  NavState x = x_tau;
  Mat15 P = P_tau;
  const ImuSample* prev = &s_tau;
  for (std::size_t i = first; i < history_.size(); ++i) {
    Entry& e = history_[i];
    ekf_propagate(x, P, *prev, e.imu, cfg_, cfg_.gravity_mps2, &e.Phi);
    e.x = x;
    e.P = P;
    prev = &e.imu;
  }
  x_ = x;
  P_ = P;
  return true;
}

std::optional<OdometryEstimate> RadarInertialEkf::add_radar(const RadarScan& scan) {
  ++stats_.scans;
  Rng rng = rng_.child(scan.seq);
  const EgoVelocityResult ev = estimate_ego_velocity(scan, cfg_.ego, rng);
  if (!initialized_) {
    ++stats_.before_init;
    const bool still = ev.status == EgoVelocityStatus::kZeroVelocity ||
                       (ev.status == EgoVelocityStatus::kOk && ev.v_R.norm() <= cfg_.init_motion_speed_mps);
    if (still) t_still_ = scan.stamp + cfg_.stamp_offset_s;
    const bool moving = ev.status == EgoVelocityStatus::kOk && ev.v_R.norm() > cfg_.init_motion_speed_mps;
    const double t_end = std::isfinite(t_still_) ? t_still_ : (init_samples_.empty() ? 0.0 : init_samples_.back().stamp);
    const bool enough = init_samples_.size() >= 2 && t_end - init_samples_.front().stamp >= cfg_.init_min_s;
    if (!(moving && enough)) return std::nullopt;
    const double t_avg = std::max(init_samples_.front().stamp + 0.5 * cfg_.init_min_s, t_end - cfg_.init_standstill_margin_s);
    initialize(std::isfinite(t_still_) ? t_avg : t_end);
  }
  if (!ev.ok()) {
    ++stats_.ego_failed;
    OdometryEstimate e = estimate();
    e.fresh = false;
    return e;
  }
  const std::size_t before = stats_.accepted;
  if (cfg_.timing == EkfTiming::kArrival) fuse_now(ev);
  else fuse_at(scan.stamp + cfg_.stamp_offset_s, ev);
  OdometryEstimate e = estimate();
  e.fresh = stats_.accepted > before;
  return e;
}

OdometryEstimate RadarInertialEkf::estimate() const {
  OdometryEstimate e;
  e.t = x_.t;
  const Mat3 R_W_S = x_.q_W_S.toRotationMatrix();
  const Vec3 t_S_B = T_S_B_.translation();
  const Vec3 w = have_last_ ? Vec3(last_imu_.gyro_rps - x_.b_g) : Vec3::Zero();
  const Vec3 lever_W = R_W_S * t_S_B;
  const Vec3 lever_rate_W = R_W_S * w.cross(t_S_B);
  e.p_W = x_.p_W + lever_W;
  e.v_W = x_.v_W + lever_rate_W;
  e.q_W_B = (x_.q_W_S * Quat(T_S_B_.linear())).normalized();
  e.has_velocity = true;
  e.has_covariance = true;
  // Body-origin errors: δp_B = δp − [R t]× δθ, δv_B = δv − [R(ω×t)]× δθ + R[t]× δb_g, δθ_B = δθ.
  Eigen::Matrix<double, 9, 15> J = Eigen::Matrix<double, 9, 15>::Zero();
  J.block<3, 3>(0, kP) = Mat3::Identity();
  J.block<3, 3>(0, kTh) = -hat(lever_W);
  J.block<3, 3>(3, kV) = Mat3::Identity();
  J.block<3, 3>(3, kTh) = -hat(lever_rate_W);
  J.block<3, 3>(3, kBg) = R_W_S * hat(t_S_B);
  J.block<3, 3>(6, kTh) = Mat3::Identity();
  e.P = J * P_ * J.transpose();
  return e;
}

}  // namespace raydar
