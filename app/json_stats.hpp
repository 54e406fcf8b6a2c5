#pragma once
// JSON forms of the metric results, shared by `raydar eval --json` and metrics.json.
#include <nlohmann/json.hpp>

#include "odometry/metrics.hpp"

namespace raydar {

// {"rmse", "mean", "median", "std", "min", "max"}, or null when there were no values.
nlohmann::ordered_json to_json(const metrics::Stats& s);
nlohmann::ordered_json to_json(const std::optional<metrics::KittiResult>& k);
nlohmann::ordered_json to_json(const metrics::EvalResult& r);

}  // namespace raydar
