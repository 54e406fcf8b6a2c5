#include "odometry/keyframe_odometry.hpp"

#include "odometry/covariance.hpp"
#include "sim/so3.hpp"

namespace raydar {

KeyframeOdometry::KeyframeOdometry(std::string id, KeyframeOdometryConfig cfg, std::uint64_t seed)
    : id_(std::move(id)), cfg_(cfg), prior_(cfg.prior, seed) {}

void KeyframeOdometry::set_calibration(const Calibration& calib) {
  calib_ = calib;
  prior_.set_calibration(calib);
}

void KeyframeOdometry::add_imu(const ImuSample& sample) { prior_.add_imu(sample); }

PointCloud apdgicp_cloud(const std::vector<Vec3>& points_R, const KeyframeOdometryConfig& cfg, KdTree* tree) {
  PointCloud c;
  c.points = preprocess(points_R, cfg.preprocess);
  *tree = KdTree(c.points);
  if (cfg.radar.axes == RadarCovarianceModel::Axes::Intended) {
    // Each point's measurement spread in its own sensor frame, folded in once (the APDGICP term
    // computed where it physically applies; see RadarCovarianceModel::Fusion in factors.hpp).
    std::vector<Vec3> normals;
    c.covs = estimate_plane_covariances(c.points, *tree, cfg.covariance_knn, &normals);
    for (std::size_t i = 0; i < c.size(); ++i) c.covs[i] = cfg.radar.fused(c.covs[i], normals[i], c.points[i]);
  } else {
    // As coded: the radar term is added at each association instead (GicpFactor).
    c.covs = estimate_plane_covariances(c.points, *tree, cfg.covariance_knn);
  }
  return c;
}

KeyframeOdometry::Frame KeyframeOdometry::make_frame(const RadarScan& scan) const {
  Frame f;
  if (cfg_.matcher == KeyframeOdometryConfig::Matcher::Apdgicp) {
    f.cloud = apdgicp_cloud(radar_points_R(scan), cfg_, &f.tree);
  } else {
    f.cloud.points = preprocess(radar_points_R(scan), cfg_.preprocess);
  }
  return f;
}

std::optional<OdometryEstimate> KeyframeOdometry::add_radar(const RadarScan& scan) {
  const std::optional<OdometryEstimate> dr = prior_.add_radar(scan);
  const std::optional<Iso3> D = dr ? std::optional<Iso3>(make_iso(dr->q_W_B, dr->p_W)) : std::nullopt;
  const Iso3& T_B_R = calib_.T_B_radar;
  // The IMU+Doppler motion since the previous scan, in the radar frame (identity while the prior
  // has no attitude yet).
  const Iso3 delta_R = D && D_prev_ ? Iso3(T_B_R.inverse() * D_prev_->inverse() * *D * T_B_R) : Iso3::Identity();
  if (D) D_prev_ = D;

  auto frame = std::make_unique<Frame>(make_frame(scan));
  bool fresh = true;
  if (!started_) {
    // The first scan is the first keyframe, at the dead-reckoning pose (gravity-aligned by the AHRS).
    started_ = true;
    T_W_Rkf_ = D.value_or(Iso3::Identity()) * T_B_R;
    prev_trans_ = Iso3::Identity();
    keyframe_ = std::move(frame);
    keyframes_ = 1;
  } else {
    const Iso3 guess = cfg_.use_prior ? Iso3(prev_trans_ * delta_R) : prev_trans_;
    const Frame& kf = *keyframe_;
    const double max_d = cfg_.registration.max_correspondence_distance_m;
    if (cfg_.matcher == KeyframeOdometryConfig::Matcher::Apdgicp) {
      const RadarCovarianceModel* as_coded = cfg_.radar.axes == RadarCovarianceModel::Axes::AsCoded ? &cfg_.radar : nullptr;
      GicpFactor factor(kf.cloud, kf.tree, frame->cloud, max_d, as_coded);
      last_ = register_scan(factor, guess, cfg_.registration);
    } else {
      NdtFactor factor(kf.ndt, frame->cloud.points, cfg_.ndt_outlier_ratio);
      last_ = register_scan(factor, guess, cfg_.registration);
    }
    Iso3 T_kf_cur = last_.T;
    if (!last_.converged) fresh = false;
    if (fresh && cfg_.transform_thresholding) {
      // The bounds are per scan interval. After rejected scans prev_trans_ is the last accepted
      // estimate (or the guess built on it) and is stale by several intervals, so the bound grows
      // with them: a fixed bound would reject every later, correct registration in a turn and the
      // method could never recover from a single failure.
      const Iso3 radar_delta = prev_trans_.inverse() * T_kf_cur;
      const double k = static_cast<double>(cfg_.use_prior ? 1 : intervals_since_fresh_);
      if (radar_delta.translation().norm() > k * cfg_.max_acceptable_trans_m ||
          so3::angle(Quat(radar_delta.linear())) > k * cfg_.max_acceptable_angle_rad)
        fresh = false;
    }
    intervals_since_fresh_ = fresh ? 1 : intervals_since_fresh_ + 1;
    if (!fresh) T_kf_cur = guess;
    prev_trans_ = T_kf_cur;
    const Iso3 T_W_R = T_W_Rkf_ * T_kf_cur;
    // Keyframe decision on every scan, fresh or not, so a method that lost track keeps running
    // (with the prior it then dead-reckons until a registration succeeds again).
    if (T_kf_cur.translation().norm() >= cfg_.keyframe_delta_trans_m ||
        so3::angle(Quat(T_kf_cur.linear())) >= cfg_.keyframe_delta_angle_rad) {
      keyframe_ = std::move(frame);
      T_W_Rkf_ = T_W_R;
      prev_trans_ = Iso3::Identity();
      ++keyframes_;
    }
  }
  if (keyframe_ && cfg_.matcher == KeyframeOdometryConfig::Matcher::Ndt && keyframe_->ndt.size() == 0 && !keyframe_->cloud.empty())
    keyframe_->ndt = GaussianVoxelMap(keyframe_->cloud.points, cfg_.ndt);
  if (fresh) {
    streak_ = 0;
  } else {
    ++failed_;
    if (++streak_ >= cfg_.divergence_streak) diverged_ = true;
  }

  const Iso3 T_W_B = T_W_Rkf_ * prev_trans_ * T_B_R.inverse();
  OdometryEstimate e;
  e.t = scan.stamp;
  e.p_W = T_W_B.translation();
  e.q_W_B = Quat(T_W_B.linear()).normalized();
  e.fresh = fresh;
  return e;
}

}  // namespace raydar
