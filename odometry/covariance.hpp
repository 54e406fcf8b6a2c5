#pragma once
// Per-point local-shape statistics from k nearest neighbours: GICP covariances (Segal et al. 2009)
// with fast_gicp's PLANE regularisation, and surface normals for point-to-plane ICP.
#include <vector>

#include "odometry/kdtree.hpp"
#include "sim/types.hpp"

namespace raydar {

// PLANE regularisation's variances (m²): along the normal and along the two tangents.
inline constexpr double kPlaneNormalVariance = 1e-3;
inline constexpr double kPlaneTangentVariance = 1.0;

// Sample covariance (1/k) of each point's k nearest neighbours in `points` (the point included),
// regularised to a unit disc: eigenvalues replaced by (1e-3, 1, 1) along (normal, tangents), so the
// shape, not the point spacing, sets the weight (fast_gicp RegularizationMethod::PLANE). A point
// with fewer than 5 neighbours gets the identity (no shape information). With `normals`, also each
// disc's unit normal (the zero vector for an identity covariance).
std::vector<Mat3> estimate_plane_covariances(const std::vector<Vec3>& points, const KdTree& tree, int k,
                                             std::vector<Vec3>* normals = nullptr);

// The PLANE-regularised covariance of one neighbourhood's sample covariance.
Mat3 plane_regularized(const Mat3& sample_cov);

// 1/n sample covariance of points[idx[0..n)], accumulated about `origin` (any nearby point).
Mat3 sample_covariance(const std::vector<Vec3>& points, const std::size_t* idx, std::size_t n, const Vec3& origin);

// Unit normal (eigenvector of the smallest eigenvalue) of a sample covariance.
Vec3 normal_of(const Mat3& sample_cov);

}  // namespace raydar
