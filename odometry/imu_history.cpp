#include "odometry/imu_history.hpp"

#include <algorithm>

namespace raydar {

bool ImuHistory::add(const ImuSample& s) {
  if (!samples_.empty() && !(s.stamp > samples_.back().stamp)) {
    ++dropped_;
    return false;
  }
  samples_.push_back(s);
  while (samples_.size() > 2 && samples_.front().stamp < s.stamp - keep_s_) samples_.pop_front();
  return true;
}

std::optional<ImuAt> ImuHistory::at(double t) const {
  if (samples_.empty()) return std::nullopt;
  auto to_at = [](const ImuSample& s, double t, bool extrapolated) {
    ImuAt a;
    a.t = t;
    a.gyro_rps = s.gyro_rps;
    a.accel_mps2 = s.accel_mps2;
    a.has_orientation = s.has_orientation;
    a.q_N_S = s.q_N_S;
    a.extrapolated = extrapolated;
    return a;
  };
  if (t <= samples_.front().stamp) return to_at(samples_.front(), t, t < samples_.front().stamp);
  if (t >= samples_.back().stamp) return to_at(samples_.back(), t, t > samples_.back().stamp);
  const auto hi = std::upper_bound(samples_.begin(), samples_.end(), t,
                                   [](double tt, const ImuSample& s) { return tt < s.stamp; });
  const ImuSample& b = *hi;
  const ImuSample& a = *(hi - 1);
  const double u = (t - a.stamp) / (b.stamp - a.stamp);
  ImuAt r;
  r.t = t;
  r.gyro_rps = (1.0 - u) * a.gyro_rps + u * b.gyro_rps;
  r.accel_mps2 = (1.0 - u) * a.accel_mps2 + u * b.accel_mps2;
  r.has_orientation = a.has_orientation && b.has_orientation;
  if (r.has_orientation) r.q_N_S = a.q_N_S.slerp(u, b.q_N_S).normalized();
  else if (a.has_orientation || b.has_orientation) {
    r.has_orientation = true;
    r.q_N_S = a.has_orientation ? a.q_N_S : b.q_N_S;
  }
  return r;
}

}  // namespace raydar
