// A world made from a scenario's `world:` section written inline, as the scenario loader makes it.
#pragma once

#include <cstdint>
#include <string>

#include "sim/config.hpp"
#include "worlds/world_config.hpp"

namespace raydar::testing {

inline World world_from_yaml(const std::string& yaml, std::uint64_t seed = 1) {
  const Config cfg = Config::from_string(yaml, "test.yaml");
  return make_world(cfg.root().section("world"), seed);
}

}  // namespace raydar::testing
