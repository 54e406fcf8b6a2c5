#include "drive/kinematic_vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "sim/so3.hpp"

namespace raydar {
namespace {

Quat orientation_along(const Vec3& tangent_W) {
  // x along the path, y horizontal to the left, z completing a right-handed frame (no roll).
  const Vec3 x = tangent_W.normalized();
  Vec3 y = Vec3::UnitZ().cross(x);
  if (y.norm() < 1e-9) y = Vec3::UnitY();
  y.normalize();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = x.cross(y);
  return Quat(R).normalized();
}

}  // namespace

BodyStates drive_kinematic(const RoutePath& path, const SpeedProfile& profile, const VehicleConfig& cfg) {
  const std::vector<double>& s = profile.s();
  const std::vector<double>& v2 = profile.v2();
  const std::size_t n = s.size();
  // Hold at sample i before leaving it; arrival time at each sample along the time law.
  std::vector<double> hold(n, 0.0), arrive(n, 0.0);
  hold[0] = path.start_hold_s();
  for (const PathStop& st : path.stops()) {
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(s.begin(), s.end(), st.s_m) - s.begin());
    hold[std::min(i, n - 1)] += st.hold_s;
  }
  hold[n - 1] += cfg.driver.end_standstill_s;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double vs = std::sqrt(v2[i]) + std::sqrt(v2[i + 1]);
    arrive[i + 1] = arrive[i] + hold[i] + (vs > 0.0 ? 2.0 * (s[i + 1] - s[i]) / vs : 0.0);
  }
  const double t_end = arrive[n - 1] + hold[n - 1];
  const double dt = 1.0 / cfg.step_hz;
  const std::size_t steps = static_cast<std::size_t>(std::floor(t_end / dt + 1e-9)) + 1;

  BodyStates out;
  out.reserve(steps);
  std::size_t i = 0;
  for (std::size_t k = 0; k < steps; ++k) {
    const double t = dt * static_cast<double>(k);
    while (i + 1 < n && arrive[i + 1] <= t) ++i;
    double sk = s[i];
    const double tau = t - arrive[i] - hold[i];
    if (i + 1 < n && tau > 0.0) {
      // Constant acceleration on the segment: a = Δ(v²)/(2Δs), s = s_i + v_i τ + a τ²/2.
      const double ds = s[i + 1] - s[i];
      const double a = ds > 0.0 ? 0.5 * (v2[i + 1] - v2[i]) / ds : 0.0;
      const double v0 = std::sqrt(v2[i]);
      sk = std::min(s[i + 1], s[i] + v0 * tau + 0.5 * a * tau * tau);
    }
    BodyState st;
    st.t = t;
    const Vec3 tan = path.tangent(sk);
    st.q_W_B = orientation_along(tan);
    st.p_W = path.position(sk) + cfg.cg_height_m * (st.q_W_B * Vec3::UnitZ());
    st.s_m = sk;
    out.push_back(st);
  }
  // Step velocities as BodyState defines them: what carries the body from t_k to t_k+1.
  for (std::size_t k = 0; k + 1 < out.size(); ++k) {
    out[k].v_W = (out[k + 1].p_W - out[k].p_W) / dt;
    out[k].omega_W = so3::log(out[k + 1].q_W_B * out[k].q_W_B.conjugate()) / dt;
  }
  return out;
}

}  // namespace raydar
