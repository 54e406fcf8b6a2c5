# A phone-grade consumer MEMS IMU, uncalibrated raw output: numbers of the InvenSense MPU-9250
# (product specification PS-MPU-9250A-01, tables of gyro and accelerometer specifications) at
# ±2000 °/s and ±8 g. Datasheet ± tolerances are read as 3σ. Units are in the key names.
rate_hz: 200                           # typical phone sensor rate (the part runs up to 1 kHz)
stamp_offset_s: 0.0                    # modelling choice
stamp_jitter_sigma_s: 0.0005           # modelling choice: host-side stamping through a sensor hub
latency_s: 0.005                       # modelling choice: FIFO + sensor hub
gyro:
  noise_density_rps_rthz: 1.745e-4     # 0.01 °/s/√Hz rate noise spectral density (MPU-9250)
  random_walk_rps2_rthz: 5.0e-6        # modelling choice: not on the datasheet
  bias_gm_sigma_rps: 1.82e-4           # modelling choice: Allan floor ~25 °/h (1.2e-4 rad/s), not on the datasheet
  bias_gm_time_s: 100.0                # modelling choice
  turn_on_bias_sigma_rps: 0.0291       # ±5 °/s initial ZRO tolerance as 3σ (MPU-9250)
  turn_on_bias_rps: [0.0, 0.0, 0.0]    # fixed part: none
  scale_factor_sigma_ppm: 10000        # ±3 % sensitivity scale-factor tolerance as 3σ (MPU-9250)
  misalignment_sigma_deg: 0.38         # ±2 % cross-axis sensitivity as 3σ: 0.0067 rad (MPU-9250)
  g_sensitivity_sigma_rps_per_mps2: 1.78e-4  # 0.1 °/s/g linear-acceleration sensitivity (MPU-6000/6050 spec; not given for the 9250)
  quantisation_rps: 1.064e-3           # 1 / 16.4 LSB/(°/s) at ±2000 °/s, 16-bit ADC
  range_rps: 34.9                      # ±2000 °/s full scale
accel:
  noise_density_mps2_rthz: 2.942e-3    # 300 µg/√Hz noise power spectral density (MPU-9250)
  random_walk_mps3_rthz: 4.0e-5        # modelling choice: not on the datasheet
  bias_gm_sigma_mps2: 4.96e-4          # modelling choice: Allan floor ~50 µg, not on the datasheet
  bias_gm_time_s: 100.0                # modelling choice
  turn_on_bias_sigma_mps2: 0.196       # ±60 mg zero-g initial tolerance (x, y; z is ±80 mg) as 3σ (MPU-9250)
  turn_on_bias_mps2: [0.0, 0.0, 0.0]   # fixed part: none
  scale_factor_sigma_ppm: 10000        # ±3 % initial sensitivity tolerance as 3σ (MPU-9250)
  misalignment_sigma_deg: 0.38         # ±2 % cross-axis sensitivity as 3σ (MPU-9250)
  quantisation_mps2: 2.394e-3          # 1 / 4096 LSB/g at ±8 g, 16-bit ADC
  range_mps2: 78.45                    # ±8 g full scale
ahrs:
  mode: emulated                       # a phone's "game rotation vector" (no magnetometer)
  heading_origin: start
  emulated:
    tilt_sigma_deg: 1.0                # modelling choice: consumer fusion tilt accuracy ~1°
    tilt_time_s: 20.0                  # modelling choice
    tilt_accel_gain: 0.3               # modelling choice: consumer filters trust the accelerometer more
    tilt_accel_time_s: 5.0             # modelling choice
    heading_drift_deg_per_h: 30.0      # modelling choice: residual yaw bias after on-line calibration
    heading_bias_gm_sigma_deg_per_h: 10.0  # modelling choice
    heading_bias_gm_time_s: 300.0      # modelling choice
    heading_arw_deg_per_rth: 0.6       # the gyro's ARW: 60 × 0.01 °/s/√Hz
  filter:
    kp_per_s: 0.1                      # modelling choice: noisier gyro, faster levelling
    ki_per_s2: 2.5e-3                  # ki ≈ kp²/4
    init_time_s: 2.0
    init_kp_per_s: 2.0
    static_bias_init: true
    accel_lowpass_time_s: 0.5          # rotation-compensated accelerometer low-pass: averages out 1–2 Hz bumps
    accel_rejection_deg: 3.0
    accel_norm_tolerance_mps2: 0.8
    rejection_timeout_s: 20.0
