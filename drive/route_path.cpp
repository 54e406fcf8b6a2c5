#include "drive/route_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "sim/error.hpp"

namespace raydar {

RoutePath RoutePath::from_route(const Route& route, double spacing_m, double smoothing_m) {
  // Distinct consecutive points, with the arc length of each along the polyline.
  std::vector<const RoutePoint*> pts;
  for (const RoutePoint& rp : route.points)
    if (pts.empty() || (rp.p_W - pts.back()->p_W).norm() > 1e-6) pts.push_back(&rp);
    else if (rp.stop) pts.back() = &rp;  // a duplicated point carrying the stop marker wins
  if (pts.size() < 2)
    throw DataError("route: needs at least 2 distinct points to drive, got " + std::to_string(pts.size()));
  std::vector<double> u(pts.size(), 0.0);
  for (std::size_t j = 1; j < pts.size(); ++j) u[j] = u[j - 1] + (pts[j]->p_W - pts[j - 1]->p_W).norm();
  const double U = u.back();

  RoutePath path;
  const std::size_t n = std::max<std::size_t>(2, static_cast<std::size_t>(std::ceil(U / spacing_m)) + 1);
  const double du = U / static_cast<double>(n - 1);
  std::vector<Vec3> raw(n);
  path.limit_.resize(n);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double uk = k + 1 == n ? U : du * static_cast<double>(k);
    while (j + 2 < pts.size() && u[j + 1] <= uk) ++j;
    const double f = std::clamp((uk - u[j]) / (u[j + 1] - u[j]), 0.0, 1.0);
    raw[k] = (1.0 - f) * pts[j]->p_W + f * pts[j + 1]->p_W;
    // A point's target speed holds until the next point; ≤ 0 means the route sets no limit.
    const double target = pts[j]->target_speed_mps;
    path.limit_[k] = target > 0.0 ? target : std::numeric_limits<double>::infinity();
  }
  path.start_hold_s_ = pts.front()->stop_s;
  for (std::size_t m = 1; m + 1 < pts.size(); ++m)
    if (pts[m]->stop) path.stops_.push_back({u[m], pts[m]->stop_s});  // s remapped after smoothing

  // Gaussian smoothing over arc length. Beyond the ends the path is continued by point reflection
  // (p(−i) = 2 p(0) − p(i)), which keeps the end points and straight ends in place.
  path.p_ = raw;
  const double sigma = smoothing_m / du;
  if (sigma > 0.1) {
    const int half = static_cast<int>(std::ceil(3.0 * sigma));
    std::vector<double> w(half + 1);
    double wsum = 0.0;
    for (int i = 0; i <= half; ++i) {
      w[i] = std::exp(-0.5 * (i / sigma) * (i / sigma));
      wsum += i == 0 ? w[i] : 2.0 * w[i];
    }
    const int N = static_cast<int>(n);
    auto at = [&](int i) -> Vec3 {
      if (i < 0) return 2.0 * raw[0] - raw[std::min(-i, N - 1)];
      if (i >= N) return 2.0 * raw[N - 1] - raw[std::max(2 * (N - 1) - i, 0)];
      return raw[i];
    };
    for (int k = 0; k < N; ++k) {
      Vec3 acc = w[0] * raw[k];
      for (int i = 1; i <= half; ++i) acc += w[i] * (at(k - i) + at(k + i));
      path.p_[k] = acc / wsum;
    }
  }

  path.s_.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) path.s_[k] = path.s_[k - 1] + (path.p_[k] - path.p_[k - 1]).norm();
  path.ds_ = path.s_.back() / static_cast<double>(n - 1);
  // Stop markers keep their sample; their arc length is the smoothed path's.
  for (PathStop& st : path.stops_) {
    const std::size_t k = std::min(n - 1, static_cast<std::size_t>(std::lround(st.s_m / du)));
    st.s_m = path.s_[k];
  }

  path.t_.resize(n);
  path.kappa_.assign(n, 0.0);
  std::vector<double> heading(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
    path.t_[k] = (path.p_[b] - path.p_[a]).normalized();
    heading[k] = std::atan2(path.t_[k].y(), path.t_[k].x());
  }
  for (std::size_t k = 1; k < n; ++k) {  // unwrap
    double d = heading[k] - heading[k - 1];
    d -= 2.0 * std::numbers::pi * std::round(d / (2.0 * std::numbers::pi));
    heading[k] = heading[k - 1] + d;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 == n ? n - 1 : k + 1;
    const double horiz = std::hypot(path.p_[b].x() - path.p_[a].x(), path.p_[b].y() - path.p_[a].y());
    if (horiz > 1e-9) path.kappa_[k] = (heading[b] - heading[a]) / horiz;
  }
  return path;
}

std::size_t RoutePath::index_at(double s, double& frac) const {
  s = std::clamp(s, 0.0, s_.back());
  std::size_t k = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  k = std::clamp<std::size_t>(k, 1, s_.size() - 1) - 1;
  const double len = s_[k + 1] - s_[k];
  frac = len > 0.0 ? std::clamp((s - s_[k]) / len, 0.0, 1.0) : 0.0;
  return k;
}

// Cubic Hermite between samples with the sample tangents (scaled by the segment length): the
// path is C¹, so a body moved along it has continuous velocity direction.
Vec3 RoutePath::position(double s) const {
  double f;
  const std::size_t k = index_at(s, f);
  const double l = s_[k + 1] - s_[k], f2 = f * f, f3 = f2 * f;
  return (2 * f3 - 3 * f2 + 1) * p_[k] + (f3 - 2 * f2 + f) * l * t_[k] + (-2 * f3 + 3 * f2) * p_[k + 1] +
         (f3 - f2) * l * t_[k + 1];
}

Vec3 RoutePath::tangent(double s) const {
  double f;
  const std::size_t k = index_at(s, f);
  const double l = s_[k + 1] - s_[k], f2 = f * f;
  const Vec3 d = (6 * f2 - 6 * f) * (p_[k] - p_[k + 1]) + (3 * f2 - 4 * f + 1) * l * t_[k] + (3 * f2 - 2 * f) * l * t_[k + 1];
  return d.norm() > 0.0 ? d.normalized() : t_[k];
}

double RoutePath::project(const Vec3& p, double s_hint, double window_m, double& lateral_m) const {
  double f;
  const std::size_t lo = index_at(s_hint - window_m, f);
  const std::size_t hi = std::min(s_.size() - 2, index_at(s_hint + window_m, f));
  double best_d2 = std::numeric_limits<double>::infinity(), best_s = s_hint;
  lateral_m = 0.0;
  for (std::size_t k = lo; k <= hi; ++k) {
    const Eigen::Vector2d a = p_[k].head<2>(), b = p_[k + 1].head<2>(), q = p.head<2>();
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double g = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d d = q - (a + g * ab);
    const double d2 = d.squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s_[k] + g * (s_[k + 1] - s_[k]);
      const double cross = ab.x() * d.y() - ab.y() * d.x();
      lateral_m = (cross >= 0.0 ? 1.0 : -1.0) * std::sqrt(d2);
    }
  }
  return best_s;
}

}  // namespace raydar
