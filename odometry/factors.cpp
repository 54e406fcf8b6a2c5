#include "odometry/factors.hpp"

#include <cmath>

namespace raydar {

Mat3 RadarCovarianceModel::covariance(const Vec3& p) const {
  const double d = p.norm();
  if (d < 1e-9) return Mat3::Zero();
  const double deg = M_PI / 180.0;
  const double s_range = d * dist_var / 400.0;
  const double s_az = d * std::sin(azimuth_var_deg * deg);
  const double s_el = d * std::sin(elevation_var_deg * deg);
  const double phi = std::atan2(p.y(), p.x());
  const Vec3 u = p / d;                                          // radial
  const Vec3 e_az(-std::sin(phi), std::cos(phi), 0.0);           // azimuth tangent
  const Vec3 e_el = u.cross(e_az);                               // elevation tangent (polar direction)
  if (axes == Axes::AsCoded) {
    // Columns of R_z(φ)R_y(θ), θ = atan2(√(x²+y²), z): (e_θ, e_φ, radial) get (s_x, s_y, s_z) =
    // (range std, azimuth std, elevation std). e_θ = ±e_el, the sign is irrelevant in e eᵀ.
    return s_range * s_range * e_el * e_el.transpose() + s_az * s_az * e_az * e_az.transpose() + s_el * s_el * u * u.transpose();
  }
  return s_range * s_range * u * u.transpose() + s_az * s_az * e_az * e_az.transpose() + s_el * s_el * e_el * e_el.transpose();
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
