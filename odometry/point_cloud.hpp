#pragma once
// A point cloud as registration sees it: contiguous positions plus the per-point attributes a
// residual needs (GICP covariances, point-to-plane normals). Attributes are empty until estimated.
#include <cstddef>
#include <vector>

#include "sim/measurements.hpp"
#include "sim/types.hpp"

namespace raydar {

struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Mat3> covs;     // GICP: one 3×3 covariance per point (odometry/covariance.hpp)
  std::vector<Vec3> normals;  // point-to-plane: one unit normal per point

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
};

// The xyz of a radar scan in the radar frame R.
inline std::vector<Vec3> radar_points_R(const RadarScan& scan) {
  std::vector<Vec3> out;
  out.reserve(scan.points.size());
  for (const RadarPoint& p : scan.points) out.emplace_back(p.x, p.y, p.z);
  return out;
}

inline std::vector<Vec3> transformed(const std::vector<Vec3>& points, const Iso3& T) {
  std::vector<Vec3> out(points.size());
  const Mat3 R = T.linear();
  const Vec3 t = T.translation();
  for (std::size_t i = 0; i < points.size(); ++i) out[i] = R * points[i] + t;
  return out;
}

}  // namespace raydar
