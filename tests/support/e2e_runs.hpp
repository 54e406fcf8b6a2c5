// Shared helpers of the end-to-end tests: scratch folders, file contents, metrics.json, run requests.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/run.hpp"

namespace raydar::e2e {

namespace fs = std::filesystem;

inline const fs::path kSrc = RAYDAR_SOURCE_DIR;

// An empty-to-be folder under the temporary directory, removed first if left from an earlier run.
inline fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("raydar_e2e_" + name);
  fs::remove_all(p);
  return p;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// A run of scenarios/<scenario> into `out` with `--set` overrides.
inline RunRequest request(const std::string& scenario, const fs::path& out, std::vector<std::string> sets,
                          bool plots = false) {
  RunRequest r;
  r.scenario_path = (kSrc / "scenarios" / scenario).string();
  r.out = out;
  r.overrides = std::move(sets);
  r.plots = plots;
  return r;
}

// metrics.json's value `key` of method `id`.
inline double metric(const nlohmann::json& m, const std::string& id, const std::string& key) {
  return m.at("methods").at(id).at(key).get<double>();
}

}  // namespace raydar::e2e
