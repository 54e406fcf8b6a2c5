#include "app/metrics_json.hpp"

#include <fstream>

#include "sim/error.hpp"

namespace raydar {

void write_metrics_json(const std::filesystem::path& file, const RunMetrics& m) {
  nlohmann::ordered_json j;
  j["scenario"] = m.scenario;
  j["seed"] = m.seed;
  j["distance_m"] = m.distance_m;
  j["duration_s"] = m.duration_s;
  j["scans"] = m.scans;
  j["sim"] = m.sim;
  j["methods"] = m.methods;
  std::ofstream out(file);
  out << j.dump(2) << "\n";
  if (!out) throw DataError(file.string() + ": write failed");
}

const std::vector<std::string>& method_metric_paths() {
  static const std::vector<std::string> paths = [] {
    std::vector<std::string> p;
    const auto stats = [&](const std::string& prefix) {
      for (const char* s : {"rmse", "mean", "median", "std", "min", "max"}) p.push_back(prefix + "." + s);
    };
    p.push_back("final_drift_pct");
    stats("ape_trans_m");
    for (const char* rpe : {"rpe_1m", "rpe_10m"})
      for (const char* part : {"trans_pct", "rot_deg"}) stats(std::string(rpe) + "." + part);
    p.insert(p.end(), {"kitti.trans_pct", "kitti.rot_deg_per_m", "nees.mean", "nees.dof", "nees.position_mean", "nees.velocity_mean",
                       "nees.attitude_mean", "nees.mean_with_body_velocity", "nees.velocity_body_mean", "heading.final_error_deg",
                       "heading.final_sigma_deg", "heading.nees_mean", "runtime_ms_per_scan",
                       "estimates_outside_truth"});
    return p;
  }();
  return paths;
}

}  // namespace raydar
