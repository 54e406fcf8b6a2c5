#pragma once
// `apdgicp`, `apdgicp_imu_prior` and `ndt`: scan-to-keyframe registration, the 4DRadarSLAM
// (hdl_graph_slam) front-end. Per scan, in the radar frame R:
//   guess   prev_trans (keyframe ← previous scan; no motion since the previous scan), times the
//           IMU+Doppler increment between the two scans when use_prior (apdgicp_imu_prior, ndt);
//   match   source = this scan, target = the keyframe scan (APDGICP or NDT);
//   reject  a registration that does not converge, or whose motion relative to the previous scan
//           exceeds max_acceptable_* per scan interval since the last accepted scan: the guess is
//           kept and the estimate is not fresh (hdl_graph_slam's rejection; 4DRadarSLAM's code
//           applies the jump anyway, see docs);
//   pose    T_W_R = T_W_Rkf · T_kf_cur;
//   key     a new keyframe when ‖t‖ ≥ keyframe_delta_trans_m or angle ≥ keyframe_delta_angle_rad
//           relative to the keyframe (full rotation angle, as 4DRadarSLAM).
#include <cstdint>
#include <memory>

#include "odometry/factors.hpp"
#include "odometry/imu_doppler.hpp"
#include "odometry/kdtree.hpp"
#include "odometry/point_cloud.hpp"
#include "odometry/preprocess.hpp"
#include "odometry/registration.hpp"
#include "odometry/scan_matcher.hpp"
#include "odometry/voxel_map.hpp"

namespace raydar {

struct KeyframeOdometryConfig {
  enum class Matcher { Apdgicp, Ndt };
  Matcher matcher = Matcher::Apdgicp;
  bool use_prior = false;
  // 4DRadarSLAM preprocessing: distance filter 2–100 m (cropped to the Hugin's 42 m), voxel grid
  // 0.1 m (scaled to the Hugin's coarser angular resolution, see docs), radius outlier 0.5 m / 1.
  PreprocessConfig preprocess{.min_range_m = 2.0, .max_range_m = 42.0, .voxel_m = 0.25, .outlier_radius_m = 0.5, .outlier_min_neighbors = 1};
  // APDGICP: k = 20 neighbours for covariances, the radar covariance model (Hugin resolutions).
  int covariance_knn = 20;
  RadarCovarianceModel radar{.dist_var = 0.54, .azimuth_var_deg = 1.25, .elevation_var_deg = 1.7,
                             .axes = RadarCovarianceModel::Axes::Intended};
  // NDT: ndt_omp defaults (resolution 1 m, 6 points per voxel, eigenvalue floor 1 %, outlier ratio
  // 0.55, step cap 0.1).
  NdtMapConfig ndt;
  double ndt_outlier_ratio = 0.55;
  // 4DRadarSLAM launch: ε_t 0.1, rotation ε 2e-3 (class default), 64 iterations, max corr 2.0 m.
  RegistrationConfig registration = [] {
    RegistrationConfig r;
    r.max_iterations = 64;
    r.rotation_eps_rad = 2e-3;
    r.translation_eps_m = 0.1;
    r.max_correspondence_distance_m = 2.0;
    r.min_inliers = 30;
    return r;
  }();
  double keyframe_delta_trans_m = 0.5;
  double keyframe_delta_angle_rad = 0.2612;  // 15°
  bool transform_thresholding = true;
  double max_acceptable_trans_m = 1.0;
  double max_acceptable_angle_rad = 3.0 * M_PI / 180.0;  // the launch's "3 degree", read as degrees
  int divergence_streak = 8;
  ImuDopplerConfig prior;
};

// A scan's cloud in the radar frame and, for APDGICP, the k-d tree over its points.
struct ScanCloud {
  PointCloud cloud;
  KdTree tree;
};

// One scan's APDGICP cloud from its preprocessed radar-frame points: the k-NN PLANE covariances
// and, with Intended axes, each point's radar covariance folded in (RadarCovarianceModel::fused).
ScanCloud apdgicp_scan_cloud(std::vector<Vec3> points_R, int covariance_knn, const RadarCovarianceModel& radar);
// The same from raw radar-frame points, preprocessed first by cfg.preprocess; `tree` is rebuilt
// over the returned points (it stays valid when the cloud is moved).
PointCloud apdgicp_cloud(const std::vector<Vec3>& points_R, const KeyframeOdometryConfig& cfg, KdTree* tree);

class KeyframeOdometry : public ScanMatcher {
 public:
  KeyframeOdometry(std::string id, KeyframeOdometryConfig cfg, std::uint64_t seed);

  std::string id() const override { return id_; }
  std::size_t keyframes() const { return keyframes_; }

 private:
  struct Frame {
    std::shared_ptr<const ScanCloud> scan;  // radar frame; shared with the methods that made the same
    GaussianVoxelMap ndt;                   // NDT, once the frame is the keyframe
    const PointCloud& cloud() const { return scan->cloud; }
  };
  Frame make_frame(const RadarScan& scan) const;
  Match match(const RadarScan& scan) override;
  // Registers the frame to the keyframe, accepts or rejects the result, and makes the frame the
  // keyframe when it has moved far enough. Returns whether the registration was accepted.
  bool track(std::unique_ptr<Frame> frame);
  // hdl_graph_slam's transform thresholding of T_kf_cur against the previous scan's prev_trans_.
  bool within_bounds(const Iso3& T_kf_cur) const;

  std::string id_;
  KeyframeOdometryConfig cfg_;
  bool started_ = false;
  std::unique_ptr<Frame> keyframe_;
  Iso3 T_W_Rkf_ = Iso3::Identity();
  Iso3 prev_trans_ = Iso3::Identity();  // T_kf_prev
  int intervals_since_fresh_ = 1;  // scan intervals spanned by prev_trans_'s staleness
  std::size_t keyframes_ = 0;
};

}  // namespace raydar
