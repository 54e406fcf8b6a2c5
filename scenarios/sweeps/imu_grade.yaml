# Drift against IMU grade on the short mine: ideal, Xsens MTi-30, VectorNav VN-100 and a consumer
# MEMS part. Heading comes from the gyro (or the AHRS) alone, so this is where IMU quality shows.
name: imu_grade
base: ../mine_short.yaml
seeds: 5
methods: [imu_doppler, ekf, ekf_lagcomp, icp_4dof]
axes:
  - key: imu.preset
    values: [ideal, xsens_mti30, vectornav_vn100, consumer_mems]
metrics: [final_drift_pct, ape_trans_m.rmse, rpe_10m.rot_deg.median]
