#pragma once
// Factories of the Doppler-inertial methods, from the scenario's `odometry.<method id>` section.
// Every key is optional; defaults are the config structs' (odometry/ego_velocity.hpp,
// imu_doppler.hpp, ekf.hpp; docs/ODOMETRY_DOPPLER.md lists them). Bad values are UsageErrors
// naming file, line and key.
//
//   odometry:
//     ekf_lagcomp: { history_s: 1.0, ego_velocity: { inlier_threshold_mps: 0.1 } }
#include <cstdint>
#include <memory>
#include <string>

#include "odometry/ekf.hpp"
#include "odometry/imu_doppler.hpp"
#include "sim/config.hpp"

namespace raydar {

ImuDopplerConfig parse_imu_doppler_config(const ConfigNode& params);
// variant: "ekf" (arrival timing), "ekf_dampened" (arrival, Doppler noise inflated
// measurement_sigma_scale = 5), "ekf_lagcomp" (lagcomp timing); the section may override timing.
EkfConfig parse_ekf_config(const ConfigNode& params, const std::string& variant);

std::unique_ptr<OdometryMethod> make_imu_doppler(const ConfigNode& params, std::uint64_t seed);
std::unique_ptr<OdometryMethod> make_ekf(const ConfigNode& params, std::uint64_t seed, const std::string& variant = "ekf");

}  // namespace raydar
