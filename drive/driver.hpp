#pragma once
// The driver: pure-pursuit path following (Coulter 1992) on the route plus a speed loop that
// tracks the speed profile (feed-forward of the profile's acceleration, proportional correction,
// grade compensation), holding still at the start, at each stop marker and at the end.
//
// Reference point: the rear-axle centre for Ackermann steering (pure pursuit's bicycle model,
// κ = 2 sin α / D, δ = atan(κ L)); the mid-point between the axles for articulated steering
// (γ = 2 atan(κ L / 2)).
#include <cstdint>

#include "drive/body_state.hpp"
#include "drive/bullet_vehicle.hpp"
#include "drive/route_path.hpp"
#include "drive/speed_profile.hpp"
#include "drive/vehicle_config.hpp"
#include "sim/rng.hpp"

namespace raydar {

class Driver {
 public:
  enum class Phase { StartHold, Driving, StopHold, EndHold, Done };

  Driver(const RoutePath& path, const SpeedProfile& profile, const VehicleConfig& cfg, std::uint64_t seed);

  // Controls for the next step from the exact state after the last one. Fills state.s_m and
  // state.lateral_m. Throws DataError when the vehicle has left the route by more than
  // driver.max_lateral_deviation_m or makes no progress for 30 s, saying where.
  VehicleControls update(BodyState& state, double dt);

  Phase phase() const { return phase_; }
  bool done() const { return phase_ == Phase::Done; }
  double s_m() const { return s_; }

 private:
  Vec3 reference_point(const BodyState& st) const;

  const RoutePath& path_;
  const SpeedProfile& profile_;
  VehicleConfig cfg_;
  Rng rng_;
  Phase phase_ = Phase::StartHold;
  double s_ = 0.0;
  double hold_left_s_ = 0.0;
  std::size_t next_stop_ = 0;
  double resume_s_ = 0.0;     // arc length of the last standstill; the profile is read past it
  double steer_ = 0.0;
  double wander_ = 0.0;       // OU state of the speed variation
  double slow_for_s_ = 0.0;   // time spent crawling while driving (stuck detection)
};

}  // namespace raydar
