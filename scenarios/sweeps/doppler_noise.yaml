# Drift against Doppler noise σ on the short mine: the parameter the study's findings hinge on.
name: doppler_noise
base: ../mine_short.yaml
seeds: 5
methods: [imu_doppler, ekf, ekf_lagcomp, icp]
axes:
  - key: radar.doppler_sigma_mps
    values: [0.0, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5]
metrics: [final_drift_pct, ape_trans_m.rmse, rpe_10m.trans_pct.median, rpe_10m.rot_deg.median]
