#pragma once
// The one place that maps a method id to its implementation.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "odometry/method.hpp"
#include "sim/config.hpp"

namespace raydar {

// Every method id, in the order reports list them.
const std::vector<std::string>& all_method_ids();

// Builds method `id` from its `odometry.<id>` section. UsageError for an unknown id.
std::unique_ptr<OdometryMethod> make_method(const std::string& id, const ConfigNode& params, std::uint64_t seed);

}  // namespace raydar
