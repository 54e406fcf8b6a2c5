# An error-free IMU for exact-truth tests: interval averages of the truth, exact stamps, and an
# AHRS that outputs the true orientation in N = W. Units are in the key names.
rate_hz: 400                           # same rate as the Xsens preset
stamp_offset_s: 0.0
stamp_jitter_sigma_s: 0.0
latency_s: 0.0
gyro:
  noise_density_rps_rthz: 0.0
  random_walk_rps2_rthz: 0.0
  bias_gm_sigma_rps: 0.0
  bias_gm_time_s: 100.0                # unused while the σ is 0
  turn_on_bias_sigma_rps: 0.0
  turn_on_bias_rps: [0.0, 0.0, 0.0]
  scale_factor_sigma_ppm: 0.0
  misalignment_sigma_deg: 0.0
  g_sensitivity_sigma_rps_per_mps2: 0.0
  quantisation_rps: 0.0
  range_rps: 0.0                       # 0 = no saturation
accel:
  noise_density_mps2_rthz: 0.0
  random_walk_mps3_rthz: 0.0
  bias_gm_sigma_mps2: 0.0
  bias_gm_time_s: 100.0
  turn_on_bias_sigma_mps2: 0.0
  turn_on_bias_mps2: [0.0, 0.0, 0.0]
  scale_factor_sigma_ppm: 0.0
  misalignment_sigma_deg: 0.0
  quantisation_mps2: 0.0
  range_mps2: 0.0
ahrs:
  mode: emulated
  heading_origin: world                # N = W: the output is the true orientation
  emulated:
    tilt_sigma_deg: 0.0
    tilt_time_s: 30.0
    tilt_accel_gain: 0.0
    tilt_accel_time_s: 10.0
    heading_drift_deg_per_h: 0.0
    heading_bias_gm_sigma_deg_per_h: 0.0
    heading_bias_gm_time_s: 600.0
    heading_arw_deg_per_rth: 0.0
  filter:
    kp_per_s: 0.1
    ki_per_s2: 2.5e-3
    init_time_s: 2.0
    init_kp_per_s: 2.0
    static_bias_init: true
    accel_lowpass_time_s: 0.5          # rotation-compensated accelerometer low-pass: averages out 1–2 Hz bumps
    accel_rejection_deg: 2.0
    accel_norm_tolerance_mps2: 0.5
    rejection_timeout_s: 20.0
