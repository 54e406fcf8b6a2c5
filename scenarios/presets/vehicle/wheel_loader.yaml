# Volvo CE wheel loader on the forest loop (study: 1.8 km, a 0.9 km loop driven twice, 13.6 km/h average).
# L150H–L180H class (Volvo product brochures): operating weight 24–29 t, wheelbase ~3.55 m, tread
# ~2.26 m, 26.5R25 tyres (diameter ~1.75 m), articulation ±37°, top speed ~36 km/h. No suspension:
# the tyres are the only vertical compliance, a 26.5R25 radial at ~4 bar deflects ~6 cm under the
# static ~69 kN wheel load (≈ 1.1 MN/m) and is lightly damped. Inertias: uniform-box estimate over
# 8.5 × 2.9 × 3.5 m (with bucket), 28 t.
model: bullet
steering: articulated       # frame steering, modelled as front/rear axles at ±half the articulation
mass_kg: 28000
inertia_kgm2: [48000, 196000, 188000]
wheelbase_m: 3.55
track_m: 2.26
wheel_radius_m: 0.875
cg_height_m: 1.4
cg_to_rear_axle_m: 1.8
body_length_m: 8.0
body_width_m: 2.9
chassis_clearance_m: 0.45
suspension:                 # tyre compliance: 2.0 Hz heave on the tyres, ζ ≈ 0.1
  stiffness_npm: 1100000
  damping_ratio: 0.1
  rest_length_m: 0.2
  travel_m: 0.12
friction_slip: 0.6          # gravel road
roll_influence: 1.0
four_wheel_drive: true
max_steer_deg: 37           # articulation angle
max_steer_rate_dps: 18      # lock to lock in ~4 s
max_drive_force_n: 120000   # rimpull at low gear is ~200 kN; driver-limited
max_brake_force_n: 110000   # ~0.4 g service brakes
max_accel_mps2: 0.6
max_decel_mps2: 1.0
max_lateral_accel_mps2: 1.2
max_speed_mps: 8.4
step_hz: 400
driver:
  lookahead_min_m: 5.0
  lookahead_time_s: 1.0
  speed_gain_per_s: 1.0
  max_lateral_deviation_m: 1.5
  speed_variation_frac: 0.0
  end_standstill_s: 3.0
mounts:                     # the same rig, on the cab roof (~3.7 m above ground)
  radar:
    xyz_m: [1.0, 0.0, 2.3]
    rpy_deg: [0.0, 2.0, 0.0]
  imu:
    xyz_m: [0.85, 0.0, 2.22]
    rpy_deg: [0.0, 0.0, 0.0]
