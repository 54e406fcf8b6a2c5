#pragma once
// The `kinematic` vehicle: no dynamics. The body origin rides cg_height above the path, x along
// the path tangent, no roll, and moves along the path with the speed profile's time law (v² linear
// in s between samples, i.e. exact constant-acceleration pieces), holding still at the start, at
// every stop marker and at the end.
#include "drive/body_state.hpp"
#include "drive/route_path.hpp"
#include "drive/speed_profile.hpp"
#include "drive/vehicle_config.hpp"

namespace raydar {

// States at t = k / cfg.step_hz from 0 until the end standstill is over.
BodyStates drive_kinematic(const RoutePath& path, const SpeedProfile& profile, const VehicleConfig& cfg);

}  // namespace raydar
