#pragma once
// The route as a vehicle drives it: the world's route polyline resampled by arc length and lightly
// smoothed (a Gaussian over arc length, ends held), so that heading and curvature are defined
// everywhere. Speed limits and stop markers are carried over from the route points.
#include <cstddef>
#include <vector>

#include "sim/types.hpp"
#include "worlds/world.hpp"

namespace raydar {

struct PathStop {
  double s_m = 0.0;     // arc length of the stop marker on the path
  double hold_s = 0.0;  // standstill duration there
};

class RoutePath {
 public:
  // spacing_m: resampling step; smoothing_m: Gaussian σ over arc length (0 = polyline as is).
  // Throws DataError for a route with fewer than 2 distinct points.
  static RoutePath from_route(const Route& route, double spacing_m = 0.25, double smoothing_m = 1.0);

  std::size_t size() const { return s_.size(); }
  double length_m() const { return s_.back(); }
  double spacing_m() const { return ds_; }
  double s(std::size_t i) const { return s_[i]; }
  const Vec3& p_W(std::size_t i) const { return p_[i]; }
  // Unit 3D tangent and horizontal curvature (1/m, positive = turning left) at sample i.
  const Vec3& tangent_W(std::size_t i) const { return t_[i]; }
  double curvature(std::size_t i) const { return kappa_[i]; }
  // The route's speed limit at sample i (m/s; +inf where the route sets none).
  double speed_limit(std::size_t i) const { return limit_[i]; }

  // Position and unit tangent at arc length s (clamped to [0, length]); cubic Hermite between samples.
  Vec3 position(double s) const;
  Vec3 tangent(double s) const;

  // Closest point of the path to p_W in the horizontal plane, searched over arc lengths
  // [s_hint − window, s_hint + window] (so a route crossing itself is not confused). Returns the
  // arc length; `lateral_m` gets the signed horizontal offset (positive = p_W left of the path).
  double project(const Vec3& p_W, double s_hint, double window_m, double& lateral_m) const;

  // Stop markers after the start, in order, and the standstill at the start.
  const std::vector<PathStop>& stops() const { return stops_; }
  double start_hold_s() const { return start_hold_s_; }

 private:
  std::size_t index_at(double s, double& frac) const;

  double ds_ = 0.25;
  std::vector<double> s_;
  std::vector<Vec3> p_;
  std::vector<Vec3> t_;
  std::vector<double> kappa_;
  std::vector<double> limit_;
  std::vector<PathStop> stops_;
  double start_hold_s_ = 0.0;
};

}  // namespace raydar
