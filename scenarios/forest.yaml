# The study's forest experiment: a 0.9 km loop through yard and forest road, driven twice,
# a Volvo wheel loader, Hugin A3 and Xsens MTi-30.
name: forest
seed: 1
world: { kind: forest }
vehicle: { preset: wheel_loader }
radar: { preset: hugin_a3 }
imu: { preset: xsens_mti30 }
methods: [imu_doppler, ekf, ekf_dampened, ekf_lagcomp, icp, icp_4dof, apdgicp, apdgicp_imu_prior, ndt]
export: { files: false, bag: false }
