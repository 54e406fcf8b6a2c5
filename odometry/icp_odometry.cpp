#include "odometry/icp_odometry.hpp"

#include "odometry/factors.hpp"
#include "odometry/point_cloud.hpp"
#include "sim/so3.hpp"

namespace raydar {

IcpOdometry::IcpOdometry(IcpOdometryConfig cfg, std::uint64_t seed)
    : ScanMatcher(cfg.prior, seed, cfg.divergence_streak), cfg_(cfg), map_(cfg.map) {}

Iso3 IcpOdometry::guess_increment_B() const {
  switch (cfg_.guess) {
    case IcpOdometryConfig::Guess::ConstantVelocity: return last_increment_B_;
    case IcpOdometryConfig::Guess::None: return Iso3::Identity();
    case IcpOdometryConfig::Guess::ImuDoppler: break;
  }
  return prior_increment_B();
}

ScanMatcher::Match IcpOdometry::match(const RadarScan& scan) {
  const Iso3 T_prior = started_ ? Iso3(T_W_B_ * guess_increment_B()) : prior_pose();
  const std::vector<Vec3> source_B = transformed(*preprocessed_scan(scan, cfg_.preprocess, products_), calib_.T_B_radar);
  bool fresh = true;
  Iso3 T = T_prior;
  if (!map_.empty()) {
    fresh = register_to_map(source_B, T_prior);
    if (fresh) T = last_.T;  // else keep the prior (norlab: a failed ICP leaves the odometry pose)
  }
  if (fresh) {
    // A failed scan is not inserted: a wrong pose would corrupt the map for the scans after it.
    map_.insert(transformed(source_B, T));
    map_.crop(T.translation(), cfg_.sensor_max_range_m);
  }
  // A failed registration measured no motion: the constant-velocity guess restarts from rest
  // rather than compounding a guess on a guess.
  if (started_) last_increment_B_ = fresh ? Iso3(T_W_B_.inverse() * T) : Iso3::Identity();
  started_ = true;
  T_W_B_ = T;
  return {T, fresh};
}

bool IcpOdometry::register_to_map(const std::vector<Vec3>& source_B, const Iso3& T_prior) {
  PointToPlaneFactor<LocalMap> factor(map_, source_B, cfg_.registration.max_correspondence_distance_m);
  RegistrationConfig rc = cfg_.registration;
  rc.four_dof = cfg_.four_dof;
  last_ = register_scan(factor, T_prior, rc);
  const Iso3 correction = last_.T * T_prior.inverse();
  const bool bounded = so3::angle(Quat(correction.linear())) <= cfg_.max_correction_rotation_rad &&
                       correction.translation().norm() <= cfg_.max_correction_translation_m;
  return last_.converged && bounded;
}

}  // namespace raydar
