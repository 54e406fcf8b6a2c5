#include "odometry/icp_odometry.hpp"

#include "odometry/factors.hpp"
#include "odometry/point_cloud.hpp"
#include "sim/so3.hpp"

namespace raydar {

IcpOdometry::IcpOdometry(IcpOdometryConfig cfg, std::uint64_t seed)
    : cfg_(cfg), prior_(cfg.prior, seed), map_(cfg.map) {}

void IcpOdometry::set_calibration(const Calibration& calib) {
  calib_ = calib;
  prior_.set_calibration(calib);
}

void IcpOdometry::add_imu(const ImuSample& sample) { prior_.add_imu(sample); }

std::optional<OdometryEstimate> IcpOdometry::add_radar(const RadarScan& scan) {
  // Dead reckoning first: its pose at this scan (held when it has no attitude yet).
  const std::optional<OdometryEstimate> dr = prior_.add_radar(scan);
  // Its increment since the previous scan; identity while it has no attitude (before the first
  // AHRS sample), so its start never appears as a jump.
  const std::optional<Iso3> D = dr ? std::optional<Iso3>(make_iso(dr->q_W_B, dr->p_W)) : std::nullopt;
  const Iso3 increment = D && D_prev_ ? Iso3(D_prev_->inverse() * *D) : Iso3::Identity();
  const Iso3 T_prior = started_ ? Iso3(T_W_B_ * increment) : D.value_or(Iso3::Identity());
  if (D) D_prev_ = D;

  const std::vector<Vec3> source_B = transformed(preprocess(radar_points_R(scan), cfg_.preprocess), calib_.T_B_radar);
  bool fresh = true;
  Iso3 T = T_prior;
  if (!map_.empty()) {
    PointToPlaneFactor<LocalMap> factor(map_, source_B, cfg_.registration.max_correspondence_distance_m);
    RegistrationConfig rc = cfg_.registration;
    rc.four_dof = cfg_.four_dof;
    last_ = register_scan(factor, T_prior, rc);
    const Iso3 correction = last_.T * T_prior.inverse();
    const bool bounded = so3::angle(Quat(correction.linear())) <= cfg_.max_correction_rotation_rad &&
                         correction.translation().norm() <= cfg_.max_correction_translation_m;
    if (last_.converged && bounded) {
      T = last_.T;
    } else {
      fresh = false;  // keep the prior (norlab: a failed ICP leaves the odometry pose)
    }
  }
  if (fresh) {
    streak_ = 0;
    // A failed scan is not inserted: a wrong pose would corrupt the map for the scans after it.
    map_.insert(transformed(source_B, T));
    map_.crop(T.translation(), cfg_.sensor_max_range_m);
  } else {
    ++failed_;
    if (++streak_ >= cfg_.divergence_streak) diverged_ = true;
  }
  started_ = true;
  T_W_B_ = T;

  OdometryEstimate e;
  e.t = scan.stamp;
  e.p_W = T.translation();
  e.q_W_B = Quat(T.linear()).normalized();
  e.fresh = fresh;
  return e;
}

}  // namespace raydar
