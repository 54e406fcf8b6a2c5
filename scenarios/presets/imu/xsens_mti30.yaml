# Xsens MTi-30 AHRS (MTi 10-series, 5th generation), as on the study's mine rig.
# Units are in the key names (rps = rad/s, mps2 = m/s², rthz = √Hz). Numbers and sources:
# the MTi 10-series datasheet (as transcribed in public code), the MTi User Manual MT0605P; docs/IMU.md.
rate_hz: 400                           # the study's IMU rate (Kubelka et al. 2024, §IV-A); MTi-30 outputs up to 400 Hz
stamp_offset_s: 0.0                    # hardware-stamped samples: the header is the sample time
stamp_jitter_sigma_s: 0.0              # modelling choice: no stamp jitter on a hardware clock
latency_s: 0.002                       # modelling choice [unverified]: ~2 ms USB/serial transport
gyro:
  noise_density_rps_rthz: 5.236e-4     # 0.03 °/s/√Hz (ARW 1.8 °/√h), datasheet transcription
  random_walk_rps2_rthz: 3.0e-6        # modelling choice: not on the datasheet; keeps the Allan floor flat to ~3000 s
  bias_gm_sigma_rps: 1.212e-4          # GM σ whose Allan hump (at 1.89 τ) plus white noise is 18 °/h = 8.73e-5 rad/s, the in-run bias stability
  bias_gm_time_s: 100.0                # modelling choice: puts the Allan floor at 100–1000 s
  turn_on_bias_sigma_rps: 3.49e-3      # 0.2 °/s bias error, transcription [unverified against the PDF]
  turn_on_bias_rps: [0.0, 0.0, 0.0]    # fixed part: none
  scale_factor_sigma_ppm: 500          # modelling choice [unverified]: residual after factory gain calibration
  misalignment_sigma_deg: 0.05         # modelling choice [unverified]: residual after factory misalignment calibration
  g_sensitivity_sigma_rps_per_mps2: 5.34e-6  # 0.003 °/s/g of the MTi-300 sibling (Movella datasheet 2023); MTi-30 value not found
  quantisation_rps: 0.0                # float output after calibration: quantisation far below the noise
  range_rps: 7.854                     # ±450 °/s full scale
accel:
  noise_density_mps2_rthz: 5.884e-4    # 60 µg/√Hz (VRW 0.035 m/s/√h), datasheet transcription
  random_walk_mps3_rthz: 5.0e-6        # modelling choice: not on the datasheet; keeps the Allan floor flat to ~3000 s
  bias_gm_sigma_mps2: 2.187e-4         # GM σ whose Allan hump plus white noise is 15 µg = 1.47e-4 m/s², the in-run bias stability
  bias_gm_time_s: 100.0                # modelling choice
  turn_on_bias_sigma_mps2: 0.025       # 0.05 m/s² bias error (transcription [unverified]) read as 2σ: levelled on gravity it gives 0.15°/axis, inside the 0.2° static spec
  turn_on_bias_mps2: [0.0, 0.0, 0.0]   # fixed part: none
  scale_factor_sigma_ppm: 500          # modelling choice [unverified]
  misalignment_sigma_deg: 0.05         # modelling choice [unverified]
  quantisation_mps2: 0.0               # float output
  range_mps2: 196.0                    # ±20 g full scale [unverified]
ahrs:
  mode: emulated                       # emulated | filter | none
  heading_origin: start                # VRU_general has no north reference: heading 0 at the first sample
  emulated:
    tilt_sigma_deg: 0.2                # roll/pitch 0.2° static accuracy (MTi User Manual MT0605P §4.3)
    tilt_time_s: 30.0                  # modelling choice (a slow filter tilt error; 10–60 s are plausible)
    tilt_accel_gain: 0.1               # modelling choice: keeps accelerating/turning tilt within the 0.5° dynamic spec
    tilt_accel_time_s: 10.0            # modelling choice: the filter's accelerometer time constant
    heading_drift_deg_per_h: 3.0       # the study (§IV-A): VRU General heading drifts ~3 °/h (not confirmed by Xsens docs)
    heading_bias_gm_sigma_deg_per_h: 1.0  # modelling choice: slow wander of the residual yaw-gyro bias
    heading_bias_gm_time_s: 600.0      # modelling choice
    heading_arw_deg_per_rth: 1.8       # the gyro's ARW: 60 × 0.03 °/s/√Hz
  filter:
    kp_per_s: 0.1                      # tilt correction time constant 10 s (tuned on the mine-like test drive, docs/IMU.md)
    ki_per_s2: 2.5e-3                  # roll/pitch bias estimation, critically damped with kp (ki = kp²/4)
    init_time_s: 2.0                   # alignment at the standstill start
    init_kp_per_s: 2.0                 # fast levelling during alignment
    static_bias_init: true             # gyro bias from the mean rate at standstill (Xsens "NoRotation" update)
    accel_lowpass_time_s: 0.5          # rotation-compensated accelerometer low-pass: averages out 1–2 Hz bumps
    accel_rejection_deg: 2.0           # ignore the accelerometer when it disagrees by more (Fusion-style rejection)
    accel_norm_tolerance_mps2: 0.5     # … or when | |f| − g | exceeds this
    rejection_timeout_s: 20.0          # recover a true tilt offset after this long
