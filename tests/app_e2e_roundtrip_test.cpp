// simulate → ROS1 bag → `raydar odometry` gives the same estimates as the in-memory run.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/e2e_runs.hpp"
#include "app/run.hpp"
#include "app/cli/verbs.hpp"
#include "sim/so3.hpp"
#include "sim/tum.hpp"

namespace fs = std::filesystem;
using namespace raydar;

namespace {
using e2e::kSrc;

fs::path scratch(const std::string& name) { return e2e::scratch("rt_" + name); }

int raydar_cli(std::vector<std::string> args) {
  args.insert(args.begin(), "raydar");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cli::run(static_cast<int>(argv.size()), argv.data());
}

void expect_same_trajectory(const fs::path& a, const fs::path& b, double tol_m, double tol_rad) {
  const PoseTrajectory ta = read_tum(a.string()), tb = read_tum(b.string());
  ASSERT_EQ(ta.size(), tb.size()) << a << " vs " << b;
  double worst_p = 0, worst_q = 0, worst_t = 0;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    worst_t = std::max(worst_t, std::abs(ta[i].t - tb[i].t));
    worst_p = std::max(worst_p, (ta[i].p_W - tb[i].p_W).norm());
    worst_q = std::max(worst_q, so3::angle(ta[i].q_W_B.conjugate() * tb[i].q_W_B));
  }
  EXPECT_LT(worst_t, 2e-9) << a;
  EXPECT_LT(worst_p, tol_m) << a;
  EXPECT_LT(worst_q, tol_rad) << a;
}
}  // namespace

TEST(AppRoundTrip, BagReplayGivesTheInMemoryEstimates) {
  // The in-memory estimates are those of the shipped car park run (every method).
  const fs::path mem = e2e::shared_run("carpark_short"), data = scratch("data"), replay_bag = scratch("bag"),
                 replay_dir = scratch("dir");
  const std::string scenario = (kSrc / "scenarios" / "carpark_short.yaml").string();
  ASSERT_EQ(raydar_cli({"simulate", scenario, "-o", data.string(), "-q"}), 0);
  ASSERT_TRUE(fs::exists(data / "dataset.bag"));
  ASSERT_TRUE(fs::exists(data / "truth.tum"));
  ASSERT_EQ(raydar_cli({"odometry", (data / "dataset.bag").string(), "-o", replay_bag.string(), "--methods",
                 "imu_doppler,ekf,icp", "--no-plots"}),
            0);
  ASSERT_EQ(raydar_cli({"odometry", data.string(), "-o", replay_dir.string(), "--methods", "imu_doppler,ekf,icp", "--no-plots"}), 0);
  // Stamps survive the bag's nanosecond clock; the float32 point fields are bit-identical, so the
  // estimates agree to round-off of the time conversion.
  for (const char* id : {"imu_doppler", "ekf", "icp"}) {
    const fs::path rel = fs::path("estimates") / (std::string(id) + ".tum");
    expect_same_trajectory(mem / rel, replay_bag / rel, 1e-4, 1e-5);
    expect_same_trajectory(mem / rel, replay_dir / rel, 1e-4, 1e-5);
  }
  EXPECT_TRUE(fs::exists(replay_bag / "metrics.json"));
}
