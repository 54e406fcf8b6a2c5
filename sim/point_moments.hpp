#pragma once
// Second moments of a set of points about a centre, as the plane fits need them (the per-point
// covariances of odometry/covariance.cpp, the surface thickness of sensors/scan_realism.cpp).
#include <cstddef>

#include "sim/types.hpp"

namespace raydar {

// Σ_j (p_j − c)(p_j − c)ᵀ over j < n, p_j = point(j), and Σ_j (p_j − c) into *sum when given.
// Only the six distinct entries are summed, in j order: d_a·d_b is d_b·d_a bit for bit, so the
// matrix is, to the bit, what `S += d * d.transpose()` gives (which also builds each outer product in
// a temporary on the stack whose reloads stall on store forwarding).
template <class Point>
Mat3 scatter_about(std::size_t n, const Vec3& c, Point&& point, Vec3* sum = nullptr) {
  Vec3 s = Vec3::Zero();
  double xx = 0.0, xy = 0.0, xz = 0.0, yy = 0.0, yz = 0.0, zz = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3 d = point(j) - c;
    s += d;
    xx += d.x() * d.x();
    xy += d.x() * d.y();
    xz += d.x() * d.z();
    yy += d.y() * d.y();
    yz += d.y() * d.z();
    zz += d.z() * d.z();
  }
  if (sum) *sum = s;
  Mat3 S;
  S << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return S;
}

}  // namespace raydar
