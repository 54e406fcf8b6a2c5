#include "odometry/covariance.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "odometry/cloud_knn.hpp"
#include "sim/point_moments.hpp"

namespace raydar {

namespace {
// Voxel side of the shared-candidate k-NN (odometry/cloud_knn.hpp). [modelling choice: speed only,
// the neighbours do not depend on it; measured on mine scans at the 0.25 m grid with raydar_bench]
constexpr double kNeighbourCell_m = 1.0;

// Eigenvalues ascending: eigenvector column 0 is the normal.
Mat3 plane_from(const Eigen::SelfAdjointEigenSolver<Mat3>& es) {
  const Vec3 values(kPlaneNormalVariance, kPlaneTangentVariance, kPlaneTangentVariance);
  return es.eigenvectors() * values.asDiagonal() * es.eigenvectors().transpose();
}
}  // namespace

Mat3 plane_regularized(const Mat3& sample_cov) {
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(sample_cov);
  return plane_from(es);
}

Mat3 sample_covariance(const std::vector<Vec3>& points, const std::size_t* idx, std::size_t n, const Vec3& origin) {
  // Moments about a nearby origin: E[ppᵀ] − μμᵀ loses digits when the points are far from 0.
  Vec3 mean;
  const Mat3 c = scatter_about(n, origin, [&](std::size_t j) -> const Vec3& { return points[idx[j]]; }, &mean) / static_cast<double>(n);
  mean /= static_cast<double>(n);
  return c - mean * mean.transpose();
}

Vec3 normal_of(const Mat3& sample_cov) {
  Eigen::SelfAdjointEigenSolver<Mat3> es;
  es.computeDirect(sample_cov);
  return es.eigenvectors().col(0).normalized();
}

std::vector<Mat3> estimate_plane_covariances(const std::vector<Vec3>& points, const KdTree& tree, int k,
                                             std::vector<Vec3>* normals) {
  std::vector<Mat3> covs(points.size(), Mat3::Identity());
  if (normals) normals->assign(points.size(), Vec3::Zero());
  // Each point's result depends only on its own neighbourhood, so the parallel visits are deterministic.
  for_each_knn(points, tree, static_cast<std::size_t>(std::max(k, 1)), kNeighbourCell_m, [&](std::size_t i, const std::size_t* idx, std::size_t n) {
    if (n < 5) return;
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(sample_covariance(points, idx, n, points[i]));
    covs[i] = plane_from(es);
    if (normals) (*normals)[i] = es.eigenvectors().col(0).normalized();
  });
  return covs;
}

}  // namespace raydar
