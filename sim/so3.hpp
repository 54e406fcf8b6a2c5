#pragma once
// SO(3) exponential and logarithm on Hamilton quaternions (Eigen), with small-angle series so
// derivatives stay exact near identity.
#include <cmath>

#include "sim/types.hpp"

namespace raydar::so3 {

inline Mat3 hat(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

inline Quat exp(const Vec3& phi) {
  const double th2 = phi.squaredNorm();
  const double th = std::sqrt(th2);
  double w, k;  // k = sin(th/2)/th
  if (th < 1e-6) {
    w = 1.0 - th2 / 8.0;
    k = 0.5 - th2 / 48.0;
  } else {
    w = std::cos(0.5 * th);
    k = std::sin(0.5 * th) / th;
  }
  return Quat(w, k * phi.x(), k * phi.y(), k * phi.z());
}

inline Vec3 log(const Quat& q_in) {
  Quat q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shortest rotation
  const Vec3 v = q.vec();
  const double n = v.norm();
  if (n < 1e-8) return (2.0 / q.w()) * v;  // atan2(n,w)*2/n → 2/w for n → 0
  return (2.0 * std::atan2(n, q.w()) / n) * v;
}

// Rotation angle of q in radians, in [0, π].
inline double angle(const Quat& q) { return log(q).norm(); }

}  // namespace raydar::so3
