# Drift against scan latency (no trigger) on the short mine: how much the ekf-rio-style filter
# suffers from fusing late scans as if measured on arrival, and what lag compensation recovers.
name: latency
base: ../mine_short.yaml
seeds: 5
methods: [imu_doppler, ekf, ekf_lagcomp]
axes:
  - key: radar.latency_s
    range: { from: 0.0, to: 0.3, steps: 7 }
metrics: [final_drift_pct, ape_trans_m.rmse, rpe_1m.trans_pct.median]
