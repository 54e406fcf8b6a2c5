# No dynamics: the body follows the (smoothed) route exactly, at a speed profile that respects the
# route's target speeds, the lateral-acceleration limit and the acceleration/braking limits, with
# the body's x along the path tangent and no roll. For analytic tests and motion without physics.
# Geometry and mounts are the pickup's (scenarios/presets/vehicle/pickup.yaml).
model: kinematic
steering: ackermann
wheelbase_m: 3.085
cg_height_m: 0.75
max_steer_deg: 30
max_accel_mps2: 1.0
max_decel_mps2: 1.5
max_lateral_accel_mps2: 1.5
max_speed_mps: 8.4
step_hz: 400
driver:
  end_standstill_s: 3.0
mounts:
  radar:
    xyz_m: [0.9, 0.0, 1.2]
    rpy_deg: [0.0, 5.0, 0.0]
  imu:
    xyz_m: [0.75, 0.0, 1.12]
    rpy_deg: [0.0, 0.0, 0.0]
