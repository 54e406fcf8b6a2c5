# Hand-pushed sensor trolley in the car park (study: a rectangle at walking pace, ~1 m/s).
# A four-wheel platform cart (0.9 × 0.6 m deck, 200 mm pneumatic wheels) carrying the rig on a mast,
# batteries and a laptop: ~45 kg. Small pneumatic tyres at ~2 bar: ~30 kN/m each, lightly damped.
# Steered by the person pushing; modelled as Ackermann on the front pair. Inertias: uniform box
# 0.9 × 0.6 × 1.0 m.
model: bullet
steering: ackermann
mass_kg: 45
inertia_kgm2: [5.1, 6.8, 4.4]
wheelbase_m: 0.7
track_m: 0.55
wheel_radius_m: 0.1
cg_height_m: 0.5
cg_to_rear_axle_m: 0.35
body_length_m: 0.9
body_width_m: 0.6
chassis_clearance_m: 0.12
suspension:                 # tyre compliance: ~8 Hz heave, ζ ≈ 0.15
  stiffness_npm: 30000
  damping_ratio: 0.15
  rest_length_m: 0.05
  travel_m: 0.02
friction_slip: 0.8          # dry asphalt / concrete
roll_influence: 1.0
four_wheel_drive: true      # pushed at the frame: the force is shared, not on two driven wheels
max_steer_deg: 40
max_steer_rate_dps: 60
max_drive_force_n: 150
max_brake_force_n: 300
max_accel_mps2: 0.3         # walking pace changes
max_decel_mps2: 0.5
max_lateral_accel_mps2: 0.5
max_speed_mps: 1.6
step_hz: 400
driver:
  lookahead_min_m: 1.5
  lookahead_time_s: 1.0
  speed_gain_per_s: 2.0
  max_lateral_deviation_m: 0.5
  speed_variation_frac: 0.05  # a person's pace wanders by a few percent
  end_standstill_s: 3.0
mounts:                     # rig on a mast at the front, radar 1.2 m above the ground
  radar:
    xyz_m: [0.35, 0.0, 0.7]
    rpy_deg: [0.0, 0.0, 0.0]
  imu:
    xyz_m: [0.25, 0.0, 0.62]
    rpy_deg: [0.0, 0.0, 0.0]
