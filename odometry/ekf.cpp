// The radar-inertial EKF's life cycle: static initialisation, IMU propagation, the scan entry point
// and the body-frame estimate (odometry/ekf.hpp). The state model is in ekf_model.cpp, the Doppler
// update in ekf_update.cpp, fusion at a scan's stamp in ekf_lagcomp.cpp.
#include <algorithm>
#include <cmath>

#include "odometry/ekf_model.hpp"

namespace raydar {

using namespace ekf;
using so3::hat;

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
  // g·(−sin θ, cos θ sin φ, cos θ cos φ) (ENU form of ekf-rio's NED static init in
  // ekf_rio/src/ekf_rio_filter.cpp).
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
  x_.t_S_R = T_S_R_.translation();
  x_.q_S_R = Quat(T_S_R_.linear()).normalized();

  P_.setZero();
  const double srp = cfg_.sigma0_roll_pitch_deg * kDeg, syaw = cfg_.sigma0_yaw_deg * kDeg;
  const double sbg = cfg_.sigma0_gyro_bias_deg * kDeg;
  for (int i = 0; i < 3; ++i) {
    P_(kP + i, kP + i) = cfg_.sigma0_p_m * cfg_.sigma0_p_m;
    P_(kV + i, kV + i) = cfg_.sigma0_v_mps * cfg_.sigma0_v_mps;
    P_(kTh + i, kTh + i) = i < 2 ? srp * srp : syaw * syaw;
    P_(kBa + i, kBa + i) = cfg_.sigma0_accel_bias_mps2 * cfg_.sigma0_accel_bias_mps2;
    P_(kBg + i, kBg + i) = sbg * sbg;
    if (cfg_.estimate_radar_extrinsic) {
      P_(kL + i, kL + i) = cfg_.sigma0_radar_lever_arm_m * cfg_.sigma0_radar_lever_arm_m;
      P_(kPhi + i, kPhi + i) = (cfg_.sigma0_radar_mount_deg * kDeg) * (cfg_.sigma0_radar_mount_deg * kDeg);
    }
  }
  initialized_ = true;
  have_last_ = true;
  last_imu_ = last;
  history_.clear();
  if (cfg_.timing != EkfTiming::kArrival) history_.push_back(Entry{last_imu_, x_, P_, MatE::Identity()});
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
  MatE Phi;
  ekf_propagate(x_, P_, last_imu_, s, cfg_, cfg_.gravity_mps2, &Phi);
  last_imu_ = s;
  if (cfg_.timing != EkfTiming::kArrival) {
    history_.push_back(Entry{s, x_, P_, Phi});
    while (history_.size() > 2 && history_.front().x.t < s.stamp - cfg_.history_s) history_.pop_front();
  }
}

// A scan ends the standstill when it is faster than init_motion_speed_mps and that speed is
// significant against the fit's own covariance (its LSQ part, the sigma_offset_mps floor taken
// off): vᵀP⁻¹v above χ²₃'s 1 − 1e-4 quantile, so the ~160 still scans of a 10 s average give a false
// start with ~1.6 % probability [modelling choice]. A still scan's fit is noise, and the speed
// alone crosses the threshold as the Doppler noise grows: at σ_d = 0.35 m/s the Hugin's still fits
// reached 0.05 m/s after 1.5 s of a 15 s standstill, and the gyro bias averaged over 1.5 s instead of
// 10 s cost `ekf_lagcomp` 5° of heading on the short mine (docs/SWEEPS.md). A noise-free fit
// (zero covariance) is significant at any speed.
bool RadarInertialEkf::shows_motion(const EgoVelocityResult& ev) const {
  if (!(ev.v_R.norm() > cfg_.init_motion_speed_mps)) return false;
  Mat3 P = ev.P_R;
  P.diagonal() -= cfg_.ego.sigma_offset_mps.cwiseAbs2();
  static const double kMotionChi2 = chi2_3dof_quantile(1.0 - 1e-4);  // 21.1
  const double d2 = ev.v_R.dot(P.ldlt().solve(ev.v_R));
  return !std::isfinite(d2) || d2 > kMotionChi2;
}

std::optional<OdometryEstimate> RadarInertialEkf::add_radar(const RadarScan& scan) {
  ++stats_.scans;
  Rng rng = rng_.child(scan.seq);
  const EgoVelocityResult ev = estimate_ego_velocity(scan, cfg_.ego, rng);
  if (!initialized_) {
    ++stats_.before_init;
    const bool moving = ev.status == EgoVelocityStatus::kOk && shows_motion(ev);
    const bool still = ev.ok() && !moving;
    if (still) t_still_ = scan.stamp + cfg_.stamp_offset_s;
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
  return body_estimate(x_, P_, have_last_ ? last_imu_.gyro_rps : x_.b_g, T_S_B_);
}

OdometryEstimate body_estimate(const NavState& x, const MatE& P, const Vec3& gyro_S, const Iso3& T_S_B) {
  OdometryEstimate e;
  e.t = x.t;
  const Mat3 R_W_S = x.q_W_S.toRotationMatrix();
  const Vec3 t_S_B = T_S_B.translation();
  const Vec3 w = gyro_S - x.b_g;
  const Vec3 lever_W = R_W_S * t_S_B;
  const Vec3 lever_rate_W = R_W_S * w.cross(t_S_B);
  e.p_W = x.p_W + lever_W;
  e.v_W = x.v_W + lever_rate_W;
  e.q_W_B = (x.q_W_S * Quat(T_S_B.linear())).normalized();
  e.has_velocity = true;
  e.has_covariance = true;
  // Body-origin errors: δp_B = δp − [R t]× δθ, δv_B = δv − [R(ω×t)]× δθ + R[t]× δb_g, δθ_B = δθ.
  Eigen::Matrix<double, 9, kErrorStates> J = Eigen::Matrix<double, 9, kErrorStates>::Zero();
  J.block<3, 3>(0, kP) = Mat3::Identity();
  J.block<3, 3>(0, kTh) = -hat(lever_W);
  J.block<3, 3>(3, kV) = Mat3::Identity();
  J.block<3, 3>(3, kTh) = -hat(lever_rate_W);
  J.block<3, 3>(3, kBg) = R_W_S * hat(t_S_B);
  J.block<3, 3>(6, kTh) = Mat3::Identity();
  e.P = J * P * J.transpose();
  return e;
}

}  // namespace raydar
