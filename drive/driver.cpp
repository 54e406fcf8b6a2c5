#include "drive/driver.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/error.hpp"

namespace raydar {
namespace {

// Standstill begins when the speed loop has brought the vehicle almost to rest near the marker (or
// it has run past it); the holding brake then takes out the last few cm/s.
constexpr double kStopCaptureM = 0.3;
constexpr double kStopCaptureMps = 0.05;
constexpr double kStopOvershootM = 0.5;
constexpr double kWanderTauS = 4.0;      // correlation time of a person's pace
constexpr double kStuckS = 30.0;

std::string where(const BodyState& st, double s) {
  std::ostringstream os;
  os.precision(2);
  os << std::fixed << "t=" << st.t << " s, route s=" << s << " m, position (" << st.p_W.x() << ", " << st.p_W.y()
     << ", " << st.p_W.z() << ") m";
  return os.str();
}

}  // namespace

Driver::Driver(const RoutePath& path, const SpeedProfile& profile, const VehicleConfig& cfg, std::uint64_t seed)
    : path_(path), profile_(profile), cfg_(cfg), rng_(Rng::stream(seed, "drive.driver")) {
  hold_left_s_ = path.start_hold_s();
}

Vec3 Driver::reference_point(const BodyState& st) const {
  const double x = cfg_.steering == SteeringKind::Articulated ? 0.5 * cfg_.wheelbase_m - cfg_.cg_to_rear_axle_m
                                                               : -cfg_.cg_to_rear_axle_m;
  return st.p_W + st.q_W_B * Vec3(x, 0.0, 0.0);
}

VehicleControls Driver::update(BodyState& st, double dt) {
  const Vec3 x_B = st.q_W_B * Vec3::UnitX();
  const double v = st.v_W.dot(x_B);
  const Vec3 p_ref = reference_point(st);
  double lateral = 0.0;
  s_ = path_.project(p_ref, s_, std::max(10.0, 3.0 * std::abs(v)), lateral);
  st.s_m = s_;
  st.lateral_m = lateral;
  if (std::abs(lateral) > cfg_.driver.max_lateral_deviation_m) {
    std::ostringstream os;
    os << "vehicle '" << cfg_.preset << "' left the route at " << where(st, s_) << ": lateral deviation "
       << std::abs(lateral) << " m exceeds vehicle.driver.max_lateral_deviation_m = "
       << cfg_.driver.max_lateral_deviation_m << " m";
    throw DataError(os.str());
  }

  VehicleControls c;
  c.steer_rad = steer_;
  // Holding brake: enough for the driver's braking limit plus the grade, so coming to rest is not
  // a jolt at the full brake force.
  auto hold = [&]() {
    c.drive_force_n = 0.0;
    c.brake_force_n = std::min(cfg_.max_brake_force_n,
                               1.2 * cfg_.mass_kg * (cfg_.max_decel_mps2 + kGravity * std::abs(x_B.z())));
    return c;
  };

  switch (phase_) {
    case Phase::StartHold:
    case Phase::StopHold:
      hold_left_s_ -= dt;
      if (hold_left_s_ > 0.0) return hold();
      phase_ = Phase::Driving;
      slow_for_s_ = 0.0;
      break;
    case Phase::EndHold:
      hold_left_s_ -= dt;
      if (hold_left_s_ <= 0.0) phase_ = Phase::Done;
      return hold();
    case Phase::Done:
      return hold();
    case Phase::Driving:
      break;
  }

  // Standstill at the next stop marker, or at the end of the route.
  const bool has_stop = next_stop_ < path_.stops().size();
  const double s_stop = has_stop ? path_.stops()[next_stop_].s_m : path_.length_m();
  if ((s_ >= s_stop - kStopCaptureM && v < kStopCaptureMps) || s_ >= s_stop + kStopOvershootM) {
    resume_s_ = std::max(s_, s_stop);
    if (has_stop) {
      phase_ = Phase::StopHold;
      hold_left_s_ = path_.stops()[next_stop_].hold_s;
      ++next_stop_;
    } else {
      phase_ = Phase::EndHold;
      hold_left_s_ = cfg_.driver.end_standstill_s;
    }
    return hold();
  }

  // Pure pursuit on the horizontal plane. Past the end the target runs on along the last tangent.
  const double Ld = std::max(cfg_.driver.lookahead_min_m, cfg_.driver.lookahead_time_s * std::abs(v));
  const double s_target = s_ + Ld;
  Vec3 target = path_.position(s_target);
  if (s_target > path_.length_m()) target += (s_target - path_.length_m()) * path_.tangent(path_.length_m());
  const Vec3 y_B = st.q_W_B * Vec3::UnitY();
  const Eigen::Vector2d d = (target - p_ref).head<2>();
  const double fx = d.dot(x_B.head<2>()), fy = d.dot(y_B.head<2>());
  const double D2 = fx * fx + fy * fy;
  const double kappa = D2 > 1e-9 ? 2.0 * fy / D2 : 0.0;  // 2 sin α / D with sin α = fy / D
  const double L = cfg_.wheelbase_m;
  const double steer_goal = cfg_.steering == SteeringKind::Articulated ? 2.0 * std::atan(0.5 * kappa * L)
                                                                       : std::atan(kappa * L);
  const double max_step = cfg_.max_steer_rate_radps * dt;
  steer_ = std::clamp(steer_ + std::clamp(steer_goal - steer_, -max_step, max_step), -cfg_.max_steer_rad,
                      cfg_.max_steer_rad);
  c.steer_rad = steer_;

  // Speed loop. The profile is read no earlier than the last standstill (it is zero there).
  const double s_prof = std::max(s_, resume_s_ + 0.05);
  if (cfg_.driver.speed_variation_frac > 0.0) {
    // Ornstein–Uhlenbeck wander with unit stationary variance.
    wander_ += -wander_ / kWanderTauS * dt + std::sqrt(2.0 * dt / kWanderTauS) * rng_.normal();
  }
  const double v_ref = profile_.speed(s_prof) * (1.0 + cfg_.driver.speed_variation_frac * wander_);
  const double a_ff = profile_.accel(s_prof);
  const double a_cmd = a_ff + cfg_.driver.speed_gain_per_s * (v_ref - v);
  // Grade: climbing needs m·g·sin(pitch) more, with sin(pitch) = x_B · z_W.
  const double force = cfg_.mass_kg * (a_cmd + kGravity * x_B.z());
  if (force >= 0.0) {
    c.drive_force_n = std::min(force, cfg_.max_drive_force_n);
    c.brake_force_n = 0.0;
  } else {
    c.drive_force_n = 0.0;
    c.brake_force_n = std::min(-force, cfg_.max_brake_force_n);
  }

  slow_for_s_ = v < 0.05 ? slow_for_s_ + dt : 0.0;
  if (slow_for_s_ > kStuckS) {
    std::ostringstream os;
    os << "vehicle '" << cfg_.preset << "' is stuck at " << where(st, s_) << ": no progress for " << kStuckS
       << " s (a slope beyond vehicle.max_drive_force_n, or an obstacle on the route)";
    throw DataError(os.str());
  }
  return c;
}

}  // namespace raydar
