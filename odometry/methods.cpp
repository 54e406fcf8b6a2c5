#include "odometry/methods.hpp"

#include "odometry/doppler_methods.hpp"
#include "odometry/scan_matching_methods.hpp"
#include "sim/error.hpp"

namespace raydar {

const std::vector<std::string>& all_method_ids() {
  static const std::vector<std::string> ids = {"imu_doppler", "ekf",     "ekf_dampened",      "ekf_lagcomp", "icp",
                                               "icp_4dof",    "apdgicp", "apdgicp_imu_prior", "ndt"};
  return ids;
}

std::unique_ptr<OdometryMethod> make_method(const std::string& id, const ConfigNode& params, std::uint64_t seed) {
  if (id == "imu_doppler") return make_imu_doppler(params, seed);
  if (id == "ekf" || id == "ekf_dampened" || id == "ekf_lagcomp") return make_ekf(params, seed, id);
  if (is_scan_matcher(id)) return make_scan_matcher(id, params, seed);
  std::string allowed;
  for (const auto& a : all_method_ids()) allowed += (allowed.empty() ? "" : ", ") + a;
  throw UsageError("unknown odometry method '" + id + "' (allowed: " + allowed + ")");
}

}  // namespace raydar
