#pragma once
// A scenario file parsed and validated up front: every section's keys are read (and so checked)
// before any work starts, so a typo fails in milliseconds, not after the world is built.
#include <cstdint>
#include <string>
#include <vector>

#include "sensors/imu_config.hpp"
#include "sensors/radar_config.hpp"
#include "recording/dataset_writer.hpp"
#include "app/suite.hpp"
#include "sim/config.hpp"
#include "drive/vehicle_config.hpp"

namespace raydar {

struct Scenario {
  Config config;
  std::string name;
  std::uint64_t seed = 1;
  ConfigNode world;        // parsed by make_world (it generates while it reads)
  VehicleConfig vehicle;
  RadarConfig radar;
  ImuConfig imu;
  std::vector<std::string> methods;
  ConfigNode odometry;     // odometry.<method id> sections
  DatasetOptions dataset;  // export: {files, bag, profile}
  bool export_enabled = false;
  double truth_rate_hz = 100.0;
  double window_s = 2.0;   // streaming window: scans and IMU are simulated and fused per window
};

// Loads SCENARIO.yaml with `--set` overrides and parses every section except the world's.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace raydar
