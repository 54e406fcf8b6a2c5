#pragma once
// The speed a driver aims for along the path: the least of the route's target speed, the vehicle's
// top speed and the lateral-acceleration limit √(a_lat / |κ|), brought to zero at the start, at
// every stop marker and at the end, and made reachable by a forward pass with the acceleration
// limit and a backward pass with the braking limit (v²(s + ds) ≤ v²(s) + 2·a·ds). Between samples v²
// is linear in s, i.e. the acceleration is piecewise constant and v is continuous.
#include <vector>

#include "drive/route_path.hpp"

namespace raydar {

struct SpeedLimits {
  double max_speed_mps = 10.0;
  double max_accel_mps2 = 1.0;
  double max_decel_mps2 = 1.5;
  double max_lateral_accel_mps2 = 2.0;
};

class SpeedProfile {
 public:
  static SpeedProfile make(const RoutePath& path, const SpeedLimits& limits);

  double speed(double s) const;  // m/s
  double accel(double s) const;  // dv/dt = d(v²/2)/ds, m/s²
  // Moving time from s = 0 to the end (stops' standstill not included), and the average speed.
  double moving_time_s() const;
  const std::vector<double>& s() const { return s_; }
  const std::vector<double>& v2() const { return v2_; }

 private:
  std::size_t segment(double s) const;
  std::vector<double> s_;
  std::vector<double> v2_;  // v² at each sample
};

}  // namespace raydar
