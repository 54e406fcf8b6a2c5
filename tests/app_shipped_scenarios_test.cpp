// Every scenario the repository ships (scenarios/*.yaml, scenarios/examples/*.yaml) loads: each key
// outside `world` is one a section reads, each method's parameters build it (load_scenario).
#include <gtest/gtest.h>

#include <filesystem>

#include "app/scenario.hpp"

namespace fs = std::filesystem;

namespace raydar {
namespace {

TEST(ShippedScenarios, EveryScenarioAndExampleLoads) {
  const fs::path src = RAYDAR_SOURCE_DIR;
  std::size_t loaded = 0;
  for (const fs::path& dir : {src / "scenarios", src / "scenarios" / "examples"}) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".yaml") continue;
      EXPECT_NO_THROW(load_scenario(e.path().string(), {})) << e.path();
      ++loaded;
    }
  }
  EXPECT_GE(loaded, 19u);  // 19 today: a moved folder must not pass by loading nothing
}

}  // namespace
}  // namespace raydar
