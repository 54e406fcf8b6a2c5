#pragma once
// A vehicle on Bullet (double precision): one rigid chassis with four btRaycastVehicle wheels over
// the world's triangle mesh (a static btBvhTriangleMeshShape). One call to step() is exactly one
// internal fixed step of 1/step_hz seconds — stepSimulation(dt, 1, dt), nothing interpolated — and
// state() reads the chassis' exact centre-of-mass transform and velocities after that step.
//
// Bullet's raycast suspension takes stiffness and damping per unit chassis mass
// (force = (k·Δl − c·v)·m); we convert from per-wheel N/m and a heave damping ratio ζ:
// k = K/m, and for four equal wheels z̈ + 4c ż + 4k z = 0 gives ω = 2√k, c = ζ√k.
#include <memory>
#include <optional>

#include "drive/body_state.hpp"
#include "drive/vehicle_config.hpp"
#include "worlds/world.hpp"

namespace raydar {

struct VehicleControls {
  double steer_rad = 0.0;     // bicycle-model front wheel angle (Ackermann) or articulation angle
  double drive_force_n = 0.0; // total, shared by the driven wheels (≥ 0)
  double brake_force_n = 0.0; // total, shared by all wheels (≥ 0)
};

class BulletVehicle {
 public:
  // Places the body at static equilibrium on the floor found under `p_route_W` (a point on the
  // route), heading along `tangent_W`. Throws DataError if there is no floor under that point.
  BulletVehicle(const TriangleMesh& mesh, const VehicleConfig& cfg, const Vec3& p_route_W, const Vec3& tangent_W);
  ~BulletVehicle();
  BulletVehicle(const BulletVehicle&) = delete;
  BulletVehicle& operator=(const BulletVehicle&) = delete;

  void step(const VehicleControls& controls);
  // One step of a brake-held standstill: the locked wheels' static friction holds the chassis
  // where it is, so the pose stays and the velocities are exactly zero (Bullet's tyre model has no
  // static friction: a braked body on a slope otherwise creeps at mm/s and turns at ~0.04 °/s,
  // which a filter's static initialisation would read as gyro bias). The next step() resumes the
  // physics from rest.
  void hold();
  // Exact state after the last step; t counts steps since the last reset_clock().
  BodyState state() const;
  void reset_clock() { steps_ = 0; }
  // Chassis velocity damping per second (Bullet's linear and angular damping), used only to let
  // the vehicle settle on its suspension before the recorded run; 0 while driving.
  void set_settling_damping(double fraction_per_s);
  double dt() const { return dt_; }

  int wheels_in_contact() const;
  // Contact points between the chassis box and the world after the last step (0 while the body
  // rides on its wheels alone; > 0 when it scrapes the floor, a bump or a wall).
  int body_contacts() const;
  // Lowest height of the chassis box's bottom corners above the floor below them (negative =
  // below the floor surface).
  double body_clearance_m() const;
  // Floor height under (x, y), searched downward from z_from; nullopt if there is none.
  std::optional<double> floor_z(double x, double y, double z_from, double depth = 10.0) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double dt_ = 1.0 / 400.0;
  std::uint64_t steps_ = 0;
  bool held_ = false;
};

}  // namespace raydar
