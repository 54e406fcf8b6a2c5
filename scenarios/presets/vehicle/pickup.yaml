# Pickup truck carrying the sensor rig on its roof through the mine (study: 4.5 km at 21 km/h average).
# Dimensions of a Toyota Hilux double cab (2016+ brochure): wheelbase 3.085 m, track 1.54 m,
# 265/65R17 tyres (diameter 0.78 m), length 5.33 m, width 1.855 m, kerb weight ~2.1 t; plus rig and
# crew → 2.3 t. Inertias: midsize-pickup values from NHTSA's measured inertial parameters
# (Heydinger et al., SAE 1999-01-1336): roll ~1000, pitch ~4500, yaw ~4800 kg m².
model: bullet
steering: ackermann
mass_kg: 2300
inertia_kgm2: [1000, 4500, 4800]
wheelbase_m: 3.085
track_m: 1.54
wheel_radius_m: 0.388
cg_height_m: 0.75           # static stability factor t/(2h) ≈ 1.0–1.1 for pickups
cg_to_rear_axle_m: 1.76     # ~57 % of the weight on the front axle (diesel, empty bed)
body_length_m: 5.33
body_width_m: 1.855
chassis_clearance_m: 0.25
suspension:                 # 1.4 Hz heave, ζ = 0.3: typical light-truck ride (1.2–1.5 Hz, ζ 0.25–0.4)
  stiffness_npm: 44500      # per wheel: m (2π·1.4 Hz)² / 4
  damping_ratio: 0.3
  rest_length_m: 0.35
  travel_m: 0.25
friction_slip: 0.7          # gravel / rock floor
roll_influence: 1.0         # side forces act at the contact patch (physical body roll in turns)
four_wheel_drive: false
max_steer_deg: 30           # kerb-to-kerb turning radius 6.4 m
max_steer_rate_dps: 40
max_drive_force_n: 12000    # 500 N m × ~14 overall first-gear ratio × 0.9 / 0.388 m ≈ 16 kN, driver-limited
max_brake_force_n: 18000    # ~0.8 g
max_accel_mps2: 1.0         # a careful driver underground
max_decel_mps2: 1.5
max_lateral_accel_mps2: 1.5
max_speed_mps: 8.4          # 30 km/h, the mine's safe limit (study: 21 km/h is close to the maximum)
step_hz: 400
driver:
  lookahead_min_m: 3.0
  lookahead_time_s: 0.7
  speed_gain_per_s: 1.5
  max_lateral_deviation_m: 1.0
  speed_variation_frac: 0.0
  end_standstill_s: 3.0
mounts:                     # rig at the front of the roof, 1.95 m above the ground
  radar:
    xyz_m: [0.9, 0.0, 1.2]
    rpy_deg: [0.0, 5.0, 0.0]  # pitched 5° down (positive pitch about B's left axis turns x down)
  imu:
    xyz_m: [0.75, 0.0, 1.12]
    rpy_deg: [0.0, 0.0, 0.0]
