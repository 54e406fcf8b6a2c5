#include "drive/speed_profile.hpp"

#include <algorithm>
#include <cmath>

namespace raydar {

SpeedProfile SpeedProfile::make(const RoutePath& path, const SpeedLimits& lim) {
  const std::size_t n = path.size();
  SpeedProfile p;
  p.s_.resize(n);
  p.v2_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.s_[i] = path.s(i);
    double v = std::min(lim.max_speed_mps, path.speed_limit(i));
    const double k = std::abs(path.curvature(i));
    if (k > 1e-9) v = std::min(v, std::sqrt(lim.max_lateral_accel_mps2 / k));
    p.v2_[i] = v * v;
  }
  p.v2_.front() = 0.0;
  p.v2_.back() = 0.0;
  for (const PathStop& st : path.stops()) {
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(p.s_.begin(), p.s_.end(), st.s_m) - p.s_.begin());
    p.v2_[std::min(i, n - 1)] = 0.0;
  }
  for (std::size_t i = 0; i + 1 < n; ++i)
    p.v2_[i + 1] = std::min(p.v2_[i + 1], p.v2_[i] + 2.0 * lim.max_accel_mps2 * (p.s_[i + 1] - p.s_[i]));
  for (std::size_t i = n - 1; i-- > 0;)
    p.v2_[i] = std::min(p.v2_[i], p.v2_[i + 1] + 2.0 * lim.max_decel_mps2 * (p.s_[i + 1] - p.s_[i]));
  return p;
}

std::size_t SpeedProfile::segment(double s) const {
  std::size_t k = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  return std::clamp<std::size_t>(k, 1, s_.size() - 1) - 1;
}

double SpeedProfile::speed(double s) const {
  if (s <= s_.front()) return 0.0;
  if (s >= s_.back()) return 0.0;
  const std::size_t k = segment(s);
  const double len = s_[k + 1] - s_[k];
  const double f = len > 0.0 ? (s - s_[k]) / len : 0.0;
  return std::sqrt(std::max(0.0, (1.0 - f) * v2_[k] + f * v2_[k + 1]));
}

double SpeedProfile::accel(double s) const {
  const std::size_t k = segment(std::clamp(s, s_.front(), s_.back()));
  const double len = s_[k + 1] - s_[k];
  return len > 0.0 ? 0.5 * (v2_[k + 1] - v2_[k]) / len : 0.0;
}

double SpeedProfile::moving_time_s() const {
  double t = 0.0;
  for (std::size_t k = 0; k + 1 < s_.size(); ++k) {
    const double vs = std::sqrt(v2_[k]) + std::sqrt(v2_[k + 1]);
    if (vs > 0.0) t += 2.0 * (s_[k + 1] - s_[k]) / vs;
  }
  return t;
}

}  // namespace raydar
