#pragma once
// Residual types for register_scan() (odometry/registration.hpp). They differ only where the
// methods differ: point-to-plane distance (libpointmatcher PointToPlaneErrorMinimizer), GICP with
// per-point covariances and the APDGICP radar covariance (Segal 2009; Zhang et al. 2023), and the
// NDT Gaussian score (Magnusson 2009). Each stores its correspondences from associate() and
// reuses them in linearize()/error() until the next associate(), as fast_gicp does.
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "odometry/covariance.hpp"
#include "odometry/kdtree.hpp"
#include "odometry/point_cloud.hpp"
#include "odometry/registration.hpp"
#include "odometry/voxel_map.hpp"
#include "sim/so3.hpp"

namespace raydar {

// ∂q/∂ξ for q = R p + t under T ⊕ ξ: [−[a]×, I₃] with a = R p.
inline Eigen::Matrix<double, 3, 6> point_jacobian(const Vec3& a) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = -so3::hat(a);
  J.rightCols<3>().setIdentity();
  return J;
}

// ---------------------------------------------------------------------------------------------
// Point-to-plane: r = nᵀ(T p − m) for the nearest target point m with normal n.
// Target: bool nearest(const Vec3& q, double radius_m, Vec3* m, Vec3* n, double* d2) const.
template <class Target>
class PointToPlaneFactor {
 public:
  PointToPlaneFactor(const Target& target, const std::vector<Vec3>& source, double max_dist_m)
      : target_(target), source_(source), max_dist_m_(max_dist_m), m_(source.size()), n_(source.size()) {}

  std::size_t size() const { return source_.size(); }

  double associate(std::size_t i, const Iso3& T) {
    double d2;
    if (!target_.nearest(T * source_[i], max_dist_m_, &m_[i], &n_[i], &d2)) return std::numeric_limits<double>::infinity();
    return d2;
  }
  double residual(std::size_t i, const Iso3& T) const { return n_[i].dot(T * source_[i] - m_[i]); }
  // Row of ∂r/∂ξ: [(a × n)ᵀ, nᵀ] (libpointmatcher's point-to-plane row).
  Vec6 jacobian(std::size_t i, const Iso3& T) const {
    const Vec3 a = T.linear() * source_[i];
    Vec6 J;
    J << a.cross(n_[i]), n_[i];
    return J;
  }
  double linearize(std::size_t i, const Iso3& T, const RobustKernel& k, Mat6& H, Vec6& b) const {
    const double r = residual(i, T);
    const Vec6 J = jacobian(i, T);
    const double s = r * r, w = k.weight(s);
    H.noalias() += w * J * J.transpose();
    b.noalias() += w * r * J;
    return 0.5 * k.rho(s);
  }
  double error(std::size_t i, const Iso3& T, const RobustKernel& k) const {
    const double r = residual(i, T);
    return 0.5 * k.rho(r * r);
  }

 private:
  const Target& target_;
  const std::vector<Vec3>& source_;
  double max_dist_m_;
  std::vector<Vec3> m_, n_;
};

// A point cloud with normals and its k-d tree, as a point-to-plane target.
struct CloudTarget {
  const PointCloud& cloud;
  const KdTree& tree;
  bool nearest(const Vec3& q, double radius_m, Vec3* m, Vec3* n, double* d2) const {
    std::size_t idx;
    if (!tree.nearest(q, radius_m, &idx, d2)) return false;
    *m = cloud.points[idx];
    *n = cloud.normals[idx];
    return true;
  }
};

// ---------------------------------------------------------------------------------------------
// APDGICP's radar measurement covariance (Zhang et al. 2023, fast_apdgicp update_correspondences):
// a Gaussian at a point p of a radar frame whose spread grows with range d = ‖p‖.
struct RadarCovarianceModel {
  enum class Axes {
    Intended,  // radial σ = d·dist_var/400, azimuth tangent d·sin σ_az, elevation tangent d·sin σ_el
    AsCoded,   // 4DRadarSLAM's R_z(φ)R_y(θ) with θ from +z: the radial axis gets d·sin σ_el and the
               // elevation tangent d·dist_var/400 (range and elevation swapped)
  };
  // How an Intended C_r joins a point's PLANE-regularised covariance C = (1e-3 along the normal n,
  // 1 m² along the tangents; odometry/covariance.hpp):
  //   NormalScaled (default): C·(1 + σ_n²/1e-3) with σ_n² = nᵀC_r n. The normal variance becomes
  //     1e-3 + σ_n², exactly what C + C_r has along n, and the disc keeps its 1000 : 1 shape.
  //   Additive: C + C_r. The PLANE disc is a unit-scale shape (its 1 m² tangent variance says "the
  //     in-plane offset to the nearest neighbour carries no information"), while C_r is a physical
  //     variance in m² that reaches it: d·sin(1.7°) = 1 m at 34 m. Its elevation and azimuth spread
  //     then sits across floors and side walls, the sum loses (or inverts) the disc's anisotropy, and
  //     the in-plane nearest-neighbour offsets between two scans' sampling grids, which are
  //     systematic, pull on rotation as hard as the surfaces' normal residuals. On ideal Eagle-like
  //     car-park scans this biased roll and pitch by −2.7e-4 / −4.1e-4 rad per keyframe
  //     (docs/ODOMETRY_SCAN_MATCHING.md); kept to reproduce it.
  enum class Fusion { NormalScaled, Additive };
  double dist_var = 0.86;          // "range uncertainty at 100 m" (4DRadarSLAM README), σ_r = d·dist_var/400
  double azimuth_var_deg = 0.5;
  double elevation_var_deg = 1.0;
  Axes axes = Axes::Intended;
  Fusion fusion = Fusion::NormalScaled;

  Mat3 covariance(const Vec3& p) const;
  // nᵀ C(p) n for a unit n (0 for n = 0).
  double variance_along(const Vec3& p, const Vec3& n) const;
  // An Intended point's GICP covariance: its PLANE covariance C_plane (unit normal n, or n = 0 for
  // an identity covariance without shape, which gets C_plane + C_r) with C_r(p) folded in by `fusion`.
  Mat3 fused(const Mat3& C_plane, const Vec3& n, const Vec3& p) const;

  bool operator==(const RadarCovarianceModel&) const = default;
};

// GICP: r = T a − b, M = (C_b + R C_a Rᵀ)⁻¹ for the nearest target point b (fast_gicp). With a
// radar model in AsCoded mode, C_r at the transformed source point is added to both covariances
// before rotation, recomputed at every association, exactly as fast_apdgicp does. (In Intended
// mode the caller adds each point's C_r in its own sensor frame to the clouds' covariances once.)
class GicpFactor {
 public:
  GicpFactor(const PointCloud& target, const KdTree& target_tree, const PointCloud& source, double max_dist_m,
             const RadarCovarianceModel* as_coded_radar = nullptr)
      : target_(target), tree_(target_tree), source_(source), max_dist_m_(max_dist_m), radar_(as_coded_radar),
        match_(source.size()), M_(source.size()) {}

  std::size_t size() const { return source_.size(); }

  double associate(std::size_t i, const Iso3& T) {
    const Vec3 q = T * source_.points[i];
    double d2;
    std::size_t j;
    if (!tree_.nearest(q, max_dist_m_, &j, &d2)) {
      match_[i] = kNone;
      return std::numeric_limits<double>::infinity();
    }
    match_[i] = static_cast<std::uint32_t>(j);
    const Mat3& R = T.linear();
    Mat3 Ca = source_.covs[i], Cb = target_.covs[j];
    if (radar_) {
      const Mat3 Cr = radar_->covariance(q);
      Ca += Cr;
      Cb += Cr;
    }
    M_[i] = (Cb + R * Ca * R.transpose()).inverse();
    return d2;
  }
  Vec3 residual(std::size_t i, const Iso3& T) const { return T * source_.points[i] - target_.points[match_[i]]; }
  Eigen::Matrix<double, 3, 6> jacobian(std::size_t i, const Iso3& T) const { return point_jacobian(T.linear() * source_.points[i]); }
  const Mat3& information(std::size_t i) const { return M_[i]; }

  double linearize(std::size_t i, const Iso3& T, const RobustKernel& k, Mat6& H, Vec6& b) const {
    const Vec3 r = residual(i, T);
    const Eigen::Matrix<double, 3, 6> J = jacobian(i, T);
    const Vec3 Mr = M_[i] * r;
    const double s = r.dot(Mr), w = k.weight(s);
    const Eigen::Matrix<double, 6, 3> JtM = J.transpose() * M_[i];
    H.noalias() += w * JtM * J;
    b.noalias() += w * J.transpose() * Mr;
    return 0.5 * k.rho(s);
  }
  double error(std::size_t i, const Iso3& T, const RobustKernel& k) const {
    const Vec3 r = residual(i, T);
    return 0.5 * k.rho(r.dot(M_[i] * r));
  }

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  const PointCloud& target_;
  const KdTree& tree_;
  const PointCloud& source_;
  double max_dist_m_;
  const RadarCovarianceModel* radar_;
  std::vector<std::uint32_t> match_;
  std::vector<Mat3> M_;
};

// ---------------------------------------------------------------------------------------------
// P2D-NDT (Magnusson 2009, eqs. 6.8–6.13; the score of PCL/ndt_omp): the cost of a transformed
// point x is Σ_voxels d1·exp(−d2/2 · (x−μ)ᵀΣ⁻¹(x−μ)) over the DIRECT7 voxels around it (d1 < 0, so
// lower is better). linearize() adds the exact Newton Hessian (including the second-order term
// of x in ω); LM damping keeps steps safe where it is indefinite.
struct NdtScoreConstants {
  double d1 = 0.0, d2 = 0.0;
  NdtScoreConstants(double outlier_ratio, double resolution_m);
};

class NdtFactor {
 public:
  NdtFactor(const GaussianVoxelMap& target, const std::vector<Vec3>& source, double outlier_ratio)
      : target_(target), source_(source), k_(outlier_ratio, target.resolution()), voxels_(source.size()), count_(source.size(), 0) {}

  std::size_t size() const { return source_.size(); }

  double associate(std::size_t i, const Iso3& T) {
    count_[i] = static_cast<std::uint8_t>(target_.direct7(T * source_[i], voxels_[i].data()));
    return count_[i] > 0 ? 0.0 : std::numeric_limits<double>::infinity();
  }
  double linearize(std::size_t i, const Iso3& T, const RobustKernel&, Mat6& H, Vec6& b) const {
    const Vec3 a = T.linear() * source_[i];
    const Vec3 q = a + T.translation();
    const Eigen::Matrix<double, 3, 6> J = point_jacobian(a);
    double cost = 0.0;
    for (int v = 0; v < count_[i]; ++v) {
      const GaussianVoxel& g = *voxels_[i][static_cast<std::size_t>(v)];
      const Vec3 x = q - g.mean;
      const Vec3 y = g.inv_cov * x;
      const double e = std::exp(-0.5 * k_.d2 * x.dot(y));
      const double c = -k_.d1 * k_.d2 * e;  // > 0
      const Vec6 Jy = J.transpose() * y;
      H.noalias() += c * (J.transpose() * g.inv_cov * J - k_.d2 * Jy * Jy.transpose());
      // Second-order term: ½ωᵀAω is the quadratic part of yᵀ Exp(ω) a, A = ½(y aᵀ + a yᵀ) − (y·a) I.
      H.topLeftCorner<3, 3>().noalias() += c * (0.5 * (y * a.transpose() + a * y.transpose()) - y.dot(a) * Mat3::Identity());
      b.noalias() += c * Jy;
      cost += k_.d1 * e;
    }
    return cost;
  }
  double error(std::size_t i, const Iso3& T, const RobustKernel&) const {
    const Vec3 q = T * source_[i];
    double cost = 0.0;
    for (int v = 0; v < count_[i]; ++v) {
      const GaussianVoxel& g = *voxels_[i][static_cast<std::size_t>(v)];
      const Vec3 x = q - g.mean;
      cost += k_.d1 * std::exp(-0.5 * k_.d2 * x.dot(g.inv_cov * x));
    }
    return cost;
  }

 private:
  const GaussianVoxelMap& target_;
  const std::vector<Vec3>& source_;
  NdtScoreConstants k_;
  std::vector<std::array<const GaussianVoxel*, 7>> voxels_;
  std::vector<std::uint8_t> count_;
};

}  // namespace raydar
