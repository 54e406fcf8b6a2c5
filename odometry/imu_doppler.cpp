#include "odometry/imu_doppler.hpp"

#include <cmath>

#include "odometry/scan_products.hpp"
#include "sim/so3.hpp"

namespace raydar {

ImuDoppler::ImuDoppler(ImuDopplerConfig cfg, std::uint64_t seed)
    : cfg_(cfg), rng_(Rng::stream(seed, "imu_doppler.ego_velocity")), imu_(cfg.imu_window_s) {}

void ImuDoppler::set_calibration(const Calibration& calib) { calib_ = calib; }

void ImuDoppler::add_imu(const ImuSample& sample) {
  if (sample.has_orientation) {
    imu_.add(sample);
    return;
  }
  // No AHRS output (`ahrs.mode: none`): integrate the gyro from a gravity-levelled start instead
  // (roll and pitch from the first specific force, body heading 0), so the method still runs.
  ImuSample s = sample;
  if (!gyro_started_) {
    const Vec3& f = s.accel_mps2;
    const double roll = std::atan2(f.y(), f.z());
    const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
    const Mat3 R_rp = (Eigen::AngleAxisd(pitch, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
    const Vec3 fwd = R_rp * calib_.T_B_imu.linear().transpose() * Vec3::UnitX();  // body x, heading 0
    q_N_S_gyro_ = Quat(Eigen::AngleAxisd(-std::atan2(fwd.y(), fwd.x()), Vec3::UnitZ()).toRotationMatrix() * R_rp);
    gyro_started_ = true;
  } else if (s.stamp > last_gyro_.stamp) {
    const Vec3 w = 0.5 * (last_gyro_.gyro_rps + s.gyro_rps);
    q_N_S_gyro_ = (q_N_S_gyro_ * so3::exp(w * (s.stamp - last_gyro_.stamp))).normalized();
  }
  last_gyro_ = s;
  s.has_orientation = true;
  s.q_N_S = q_N_S_gyro_;
  imu_.add(s);
}

std::optional<OdometryEstimate> ImuDoppler::add_radar(const RadarScan& scan) {
  const double t = scan.stamp + cfg_.stamp_offset_s;
  const std::optional<ImuAt> imu = imu_.at(t);
  if (!imu || !imu->has_orientation) return std::nullopt;  // no attitude yet: nothing to integrate in

  const Mat3 R_B_S = calib_.T_B_imu.linear();
  const Quat q_W_B = (imu->q_N_S * Quat(R_B_S.transpose())).normalized();  // W ≡ N
  const Vec3 omega_B = R_B_S * imu->gyro_rps;

  // A per-scan child stream keeps RANSAC draws independent of how many scans came before.
  // Shared with every method that runs this dead reckoning on the scan (the scan matchers' priors):
  // the fit is a function of the scan, the configuration and the stream alone.
  struct Key {
    EgoVelocityConfig cfg;
    Rng rng;
    bool operator==(const Key&) const = default;
  };
  const Key key{cfg_.ego, rng_.child(scan.seq)};
  last_ev_ = *shared_product<EgoVelocityResult>(products_, scan, key, [&] {
    Rng rng = key.rng;
    return estimate_ego_velocity(scan, key.cfg, rng);
  });
  const bool fresh = last_ev_.ok();
  Vec3 v_W = v_W_;  // a failed scan holds the previous velocity (constant-velocity assumption)
  if (fresh) {
    const BodyVelocity bv = body_velocity_from_radar(last_ev_.v_R, last_ev_.P_R, calib_.T_B_radar,
                                                     cfg_.lever_arm_compensation ? omega_B : Vec3::Zero());
    v_W = q_W_B * bv.v_B;
  } else {
    ++failed_;
  }

  if (!started_) {
    started_ = true;
    p_W_.setZero();
  } else {
    const double dt = t - t_;
    if (dt > 0.0) {
      if (cfg_.integration == ImuDopplerConfig::Integration::kTrapezoid)
        p_W_ += 0.5 * (v_W_ + v_W) * dt;
      else
        p_W_ += v_W * dt;
    }
  }
  t_ = t;
  v_W_ = v_W;

  StampedPose sp;
  sp.t = t;
  sp.p_W = p_W_;
  sp.q_W_B = q_W_B;
  poses_.push_back(sp);
  while (poses_.size() > cfg_.pose_history) poses_.pop_front();

  OdometryEstimate e;
  e.t = t;
  e.p_W = p_W_;
  e.q_W_B = q_W_B;
  e.v_W = v_W;
  e.has_velocity = true;
  e.has_covariance = false;
  e.fresh = fresh;
  return e;
}

std::optional<StampedPose> ImuDoppler::pose() const {
  if (poses_.empty()) return std::nullopt;
  return poses_.back();
}

std::optional<StampedPose> ImuDoppler::pose_at(double t, double tol_s) const {
  for (auto it = poses_.rbegin(); it != poses_.rend(); ++it)
    if (std::abs(it->t - t) <= tol_s) return *it;
  return std::nullopt;
}

std::optional<Iso3> ImuDoppler::increment(double t_from, double t_to, double tol_s) const {
  const auto a = pose_at(t_from, tol_s);
  const auto b = pose_at(t_to, tol_s);
  if (!a || !b) return std::nullopt;
  return a->T_W_B().inverse() * b->T_W_B();
}

}  // namespace raydar
