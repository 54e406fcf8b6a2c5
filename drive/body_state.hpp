#pragma once
// The exact state of the vehicle body at one fixed simulation step (read from the rigid body after
// the step, never interpolated), plus where it is along the route.
#include <vector>

#include "sim/types.hpp"

namespace raydar {

struct BodyState {
  double t = 0.0;
  Vec3 p_W = Vec3::Zero();         // body origin (centre of mass)
  Quat q_W_B = Quat::Identity();
  // Velocities over the step that follows (t, t + dt]: semi-implicit Euler moves the body by
  // exactly v_W·dt and rotates it by exp(omega_W·dt) (Bullet), so (v[k] − v[k−1]) / dt is the
  // integrator's acceleration at t_k. For the kinematic vehicle: instantaneous values.
  Vec3 v_W = Vec3::Zero();         // centre-of-mass velocity
  Vec3 omega_W = Vec3::Zero();     // angular velocity, world frame
  double s_m = 0.0;                // arc length along the route of the driver's reference point
  double lateral_m = 0.0;          // signed horizontal offset of that point from the route (left +)
  int body_contacts = 0;           // chassis–world contact points (Bullet; 0 = riding on the wheels)
};

using BodyStates = std::vector<BodyState>;

}  // namespace raydar
