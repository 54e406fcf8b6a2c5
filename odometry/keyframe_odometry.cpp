#include "odometry/keyframe_odometry.hpp"

#include "odometry/covariance.hpp"
#include "odometry/scan_products.hpp"
#include "sim/so3.hpp"

namespace raydar {

KeyframeOdometry::KeyframeOdometry(std::string id, KeyframeOdometryConfig cfg, std::uint64_t seed)
    : ScanMatcher(cfg.prior, seed, cfg.divergence_streak), id_(std::move(id)), cfg_(cfg) {}

ScanCloud apdgicp_scan_cloud(std::vector<Vec3> points_R, int covariance_knn, const RadarCovarianceModel& radar) {
  ScanCloud s;
  PointCloud& c = s.cloud;
  c.points = std::move(points_R);
  s.tree = KdTree(c.points);
  if (radar.axes == RadarCovarianceModel::Axes::Intended) {
    // Each point's measurement spread in its own sensor frame, folded in once (the APDGICP term
    // computed where it physically applies; see RadarCovarianceModel::Fusion in factors.hpp).
    std::vector<Vec3> normals;
    c.covs = estimate_plane_covariances(c.points, s.tree, covariance_knn, &normals);
    for (std::size_t i = 0; i < c.size(); ++i) c.covs[i] = radar.fused(c.covs[i], normals[i], c.points[i]);
  } else {
    // As coded: the radar term is added at each association instead (GicpFactor).
    c.covs = estimate_plane_covariances(c.points, s.tree, covariance_knn);
  }
  return s;
}

PointCloud apdgicp_cloud(const std::vector<Vec3>& points_R, const KeyframeOdometryConfig& cfg, KdTree* tree) {
  ScanCloud s = apdgicp_scan_cloud(preprocess(points_R, cfg.preprocess), cfg.covariance_knn, cfg.radar);
  *tree = std::move(s.tree);
  return std::move(s.cloud);
}

KeyframeOdometry::Frame KeyframeOdometry::make_frame(const RadarScan& scan) const {
  // Both APDGICP methods make the same cloud of a scan, and NDT the same preprocessed points, so
  // they are made once per scan when the suite shares its products (odometry/scan_products.hpp).
  Frame f;
  const std::shared_ptr<const std::vector<Vec3>> points = preprocessed_scan(scan, cfg_.preprocess, products_);
  if (cfg_.matcher == KeyframeOdometryConfig::Matcher::Apdgicp) {
    struct Key {
      PreprocessConfig preprocess;
      int covariance_knn;
      RadarCovarianceModel radar;
      bool operator==(const Key&) const = default;
    };
    f.scan = shared_product<ScanCloud>(products_, scan, Key{cfg_.preprocess, cfg_.covariance_knn, cfg_.radar},
                                       [&] { return apdgicp_scan_cloud(*points, cfg_.covariance_knn, cfg_.radar); });
  } else {
    auto s = std::make_shared<ScanCloud>();
    s->cloud.points = *points;
    f.scan = std::move(s);
  }
  return f;
}

ScanMatcher::Match KeyframeOdometry::match(const RadarScan& scan) {
  const Iso3& T_B_R = calib_.T_B_radar;
  auto frame = std::make_unique<Frame>(make_frame(scan));
  bool fresh = true;
  if (!started_) {
    // The first scan is the first keyframe, at the dead-reckoning pose (gravity-aligned by the AHRS).
    started_ = true;
    T_W_Rkf_ = prior_pose() * T_B_R;
    prev_trans_ = Iso3::Identity();
    keyframe_ = std::move(frame);
    keyframes_ = 1;
  } else {
    fresh = track(std::move(frame));
  }
  if (keyframe_ && cfg_.matcher == KeyframeOdometryConfig::Matcher::Ndt && keyframe_->ndt.size() == 0 && !keyframe_->cloud().empty())
    keyframe_->ndt = GaussianVoxelMap(keyframe_->cloud().points, cfg_.ndt);
  return {T_W_Rkf_ * prev_trans_ * T_B_R.inverse(), fresh};
}

bool KeyframeOdometry::track(std::unique_ptr<Frame> frame) {
  // The IMU+Doppler motion since the previous scan, in the radar frame, on top of prev_trans_.
  const Iso3 guess = cfg_.use_prior ? Iso3(prev_trans_ * prior_increment_R()) : prev_trans_;
  const Frame& kf = *keyframe_;
  const double max_d = cfg_.registration.max_correspondence_distance_m;
  if (cfg_.matcher == KeyframeOdometryConfig::Matcher::Apdgicp) {
    const RadarCovarianceModel* as_coded = cfg_.radar.axes == RadarCovarianceModel::Axes::AsCoded ? &cfg_.radar : nullptr;
    GicpFactor factor(kf.cloud(), kf.scan->tree, frame->cloud(), max_d, as_coded);
    last_ = register_scan(factor, guess, cfg_.registration);
  } else {
    NdtFactor factor(kf.ndt, frame->cloud().points, cfg_.ndt_outlier_ratio);
    last_ = register_scan(factor, guess, cfg_.registration);
  }
  const bool fresh = last_.converged && within_bounds(last_.T);
  intervals_since_fresh_ = fresh ? 1 : intervals_since_fresh_ + 1;
  const Iso3 T_kf_cur = fresh ? last_.T : guess;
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
  return fresh;
}

bool KeyframeOdometry::within_bounds(const Iso3& T_kf_cur) const {
  if (!cfg_.transform_thresholding) return true;
  // The bounds are per scan interval. After rejected scans prev_trans_ is the last accepted
  // estimate (or the guess built on it) and is stale by several intervals, so the bound grows
  // with them: a fixed bound would reject every later, correct registration in a turn and the
  // method could never recover from a single failure.
  const Iso3 radar_delta = prev_trans_.inverse() * T_kf_cur;
  const double k = static_cast<double>(cfg_.use_prior ? 1 : intervals_since_fresh_);
  return !(radar_delta.translation().norm() > k * cfg_.max_acceptable_trans_m ||
           so3::angle(Quat(radar_delta.linear())) > k * cfg_.max_acceptable_angle_rad);
}

}  // namespace raydar
