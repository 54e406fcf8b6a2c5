#include "odometry/factors.hpp"

#include <cmath>

namespace raydar {

namespace {
// The three principal axes of C_r at p and their variances (d = ‖p‖ > 0).
struct RadarAxes {
  Vec3 axis[3];
  double var[3];
};
RadarAxes radar_axes(const RadarCovarianceModel& m, const Vec3& p, double d) {
  const double deg = M_PI / 180.0;
  const double s_range = d * m.dist_var / 400.0;
  const double s_az = d * std::sin(m.azimuth_var_deg * deg);
  const double s_el = d * std::sin(m.elevation_var_deg * deg);
  const double phi = std::atan2(p.y(), p.x());
  const Vec3 u = p / d;                                 // radial
  const Vec3 e_az(-std::sin(phi), std::cos(phi), 0.0);  // azimuth tangent
  const Vec3 e_el = u.cross(e_az);                      // elevation tangent (polar direction)
  if (m.axes == RadarCovarianceModel::Axes::AsCoded) {
    // Columns of R_z(φ)R_y(θ), θ = atan2(√(x²+y²), z): (e_θ, e_φ, radial) get (s_x, s_y, s_z) =
    // (range std, azimuth std, elevation std). e_θ = ±e_el, the sign is irrelevant in e eᵀ.
    return {{e_el, e_az, u}, {s_range * s_range, s_az * s_az, s_el * s_el}};
  }
  return {{u, e_az, e_el}, {s_range * s_range, s_az * s_az, s_el * s_el}};
}
}  // namespace

Mat3 RadarCovarianceModel::covariance(const Vec3& p) const {
  const double d = p.norm();
  if (d < 1e-9) return Mat3::Zero();
  const RadarAxes a = radar_axes(*this, p, d);
  Mat3 C = Mat3::Zero();
  for (int k = 0; k < 3; ++k) C.noalias() += a.var[k] * a.axis[k] * a.axis[k].transpose();
  return C;
}

double RadarCovarianceModel::variance_along(const Vec3& p, const Vec3& n) const {
  const double d = p.norm();
  if (d < 1e-9) return 0.0;
  const RadarAxes a = radar_axes(*this, p, d);
  double v = 0.0;
  for (int k = 0; k < 3; ++k) v += a.var[k] * a.axis[k].dot(n) * a.axis[k].dot(n);
  return v;
}

Mat3 RadarCovarianceModel::fused(const Mat3& C_plane, const Vec3& n, const Vec3& p) const {
  if (fusion == Fusion::Additive || n.squaredNorm() < 0.5) return C_plane + covariance(p);
  return C_plane * (1.0 + variance_along(p, n) / kPlaneNormalVariance);
}

NdtScoreConstants::NdtScoreConstants(double outlier_ratio, double resolution_m) {
  // Magnusson 2009 eq. 6.8: a Gaussian plus a uniform outlier floor, fitted by −d1·exp(−d2/2·m) − d3.
  const double c1 = 10.0 * (1.0 - outlier_ratio);
  const double c2 = outlier_ratio / (resolution_m * resolution_m * resolution_m);
  const double d3 = -std::log(c2);
  d1 = -std::log(c1 + c2) - d3;
  d2 = -2.0 * std::log((-std::log(c1 * std::exp(-0.5) + c2) - d3) / d1);
}

}  // namespace raydar
