# VectorNav VN-100 (MEMS IMU/AHRS). Units are in the key names. Numbers and sources:
# a public Kalibr IMU yaml citing the VectorNav datasheet and support, the VN-100 User Manual UM001; docs/IMU.md.
rate_hz: 400                           # the AHRS output rate used here (IMU samples internally at 800 Hz, UM001)
stamp_offset_s: 0.0                    # hardware-stamped samples
stamp_jitter_sigma_s: 0.0              # modelling choice
latency_s: 0.002                       # modelling choice [unverified]
gyro:
  noise_density_rps_rthz: 6.11e-5      # 0.0035 °/s/√Hz (public Kalibr yaml citing the datasheet; VectorNav support: ARW 6.1e-5)
  random_walk_rps2_rthz: 1.5e-6        # modelling choice: keeps the Allan floor flat to ~3000 s
  bias_gm_sigma_rps: 7.58e-5           # GM σ whose Allan hump is 10 °/h = 4.85e-5 rad/s (in-run stability "<10 °/h" [unverified])
  bias_gm_time_s: 100.0                # modelling choice
  turn_on_bias_sigma_rps: 8.7e-4       # modelling choice [unverified]: 0.05 °/s after VectorNav's calibration
  turn_on_bias_rps: [0.0, 0.0, 0.0]    # fixed part: none
  scale_factor_sigma_ppm: 1000         # modelling choice [unverified]
  misalignment_sigma_deg: 0.05         # modelling choice [unverified]
  g_sensitivity_sigma_rps_per_mps2: 1.8e-5  # modelling choice [unverified]: 0.01 °/s/g, typical calibrated MEMS
  quantisation_rps: 0.0                # float output
  range_rps: 34.9                      # ±2000 °/s full scale
accel:
  noise_density_mps2_rthz: 1.373e-3    # 0.14 mg/√Hz (Kalibr yaml citing the datasheet; VectorNav support: VRW 1.4e-3)
  random_walk_mps3_rthz: 5.0e-5        # VectorNav support via the same Kalibr yaml
  bias_gm_sigma_mps2: 0.0              # the random walk alone gives an Allan floor of ~30 µg (< 0.04 mg stability)
  bias_gm_time_s: 100.0                # unused while the σ is 0
  turn_on_bias_sigma_mps2: 0.02        # modelling choice [unverified]: ~2 mg after calibration
  turn_on_bias_mps2: [0.0, 0.0, 0.0]   # fixed part: none
  scale_factor_sigma_ppm: 1000         # modelling choice [unverified]
  misalignment_sigma_deg: 0.05         # modelling choice [unverified]
  quantisation_mps2: 0.0               # float output
  range_mps2: 156.9                    # ±16 g full scale
ahrs:
  mode: emulated                       # emulated | filter | none
  heading_origin: start                # without magnetometer the heading is relative to the start
  emulated:
    tilt_sigma_deg: 0.5                # pitch/roll 0.5° RMS [unverified]
    tilt_time_s: 30.0                  # modelling choice
    tilt_accel_gain: 0.15              # modelling choice
    tilt_accel_time_s: 10.0            # modelling choice
    heading_drift_deg_per_h: 10.0      # modelling choice: a weaker heading than the MTi-30's: residual bias at the in-run stability
    heading_bias_gm_sigma_deg_per_h: 3.0  # modelling choice
    heading_bias_gm_time_s: 600.0      # modelling choice
    heading_arw_deg_per_rth: 0.21      # the gyro's ARW: 60 × 0.0035 °/s/√Hz
  filter:
    kp_per_s: 0.1                      # tilt correction time constant 10 s (tuned on the mine-like test drive, docs/IMU.md)
    ki_per_s2: 2.5e-3
    init_time_s: 2.0
    init_kp_per_s: 2.0
    static_bias_init: true
    accel_lowpass_time_s: 0.5          # rotation-compensated accelerometer low-pass: averages out 1–2 Hz bumps
    accel_rejection_deg: 2.0
    accel_norm_tolerance_mps2: 0.5
    rejection_timeout_s: 20.0
