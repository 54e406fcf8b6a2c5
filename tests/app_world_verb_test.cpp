// `raydar world`: writes the mesh, tables, summary and previews atomically; refuses to overwrite
// without --force; a bad key anywhere in the scenario (not only in `world`) leaves no output folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <png.h>

#include "app/cli/verbs.hpp"
#include "tests/support/cli_run.hpp"
#include "worlds/ply.hpp"

namespace raydar {
namespace {

namespace fs = std::filesystem;

using ::raydar::testing::raydar_cli;

fs::path world_scenario(const std::string& name, const std::string& world) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p) << "name: t\nseed: 3\nworld: " << world << "\n";
  return p;
}

TEST(WorldVerb, WritesMeshRouteMaterialsSummaryAndPreviews) {
  const fs::path out = fs::path(::testing::TempDir()) / "world_verb_box";
  fs::remove_all(out);
  const fs::path sc = world_scenario("world_verb_box.yaml", "{ kind: box, length_m: 12 }");
  ASSERT_EQ(raydar_cli({"world", sc.string(), "-o", out.string(), "--width", "160"}).rc, 0);
  for (const char* f : {"mesh.ply", "route.csv", "materials.csv", "world.json", "preview_top.png", "preview_start.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out.string() + ".tmp-world"));
  const TriangleMesh m = read_mesh_ply((out / "mesh.ply").string());
  EXPECT_EQ(m.triangle_count(), 12u * 10u * 2u + 10u);  // 1 m floor grid + 5 wall/ceiling quads
  std::ifstream route(out / "route.csv");
  std::string header;
  std::getline(route, header);
  EXPECT_EQ(header, "s_m,x,y,z,target_speed_mps,stop,stop_s");
  // The previews are real PNGs of the requested size.
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&img, (out / "preview_top.png").string().c_str()), 0);
  EXPECT_EQ(img.width, 160u);
  EXPECT_EQ(img.height, 120u);
  png_image_free(&img);

  // Existing output: refused without --force, replaced with it.
  EXPECT_EQ(raydar_cli({"world", sc.string(), "-o", out.string(), "--no-preview"}).rc, 2);
  EXPECT_EQ(raydar_cli({"world", sc.string(), "-o", out.string(), "--no-preview", "--force"}).rc, 0);
  EXPECT_FALSE(fs::exists(out / "preview_top.png"));
  fs::remove_all(out);
}

TEST(WorldVerb, BadParameterExitsWithUsageErrorAndWritesNothing) {
  const fs::path out = fs::path(::testing::TempDir()) / "world_verb_bad";
  fs::remove_all(out);
  const fs::path sc = world_scenario("world_verb_bad.yaml", "{ kind: box, floor_material: lava }");
  EXPECT_EQ(raydar_cli({"world", sc.string(), "-o", out.string()}).rc, 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp-world"));
}

// A scenario of a small box world with `extra` appended (more top-level keys).
fs::path box_scenario(const std::string& name, const std::string& extra) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p) << "name: t\nseed: 3\nworld: { kind: box, length_m: 12 }\n" << extra;
  return p;
}

// Every key of the scenario is checked, through the loader `run` uses, before or right after the
// world is built; each bad key exits 2 naming it, and nothing is left beside OUT.
TEST(WorldVerb, ChecksEveryScenarioKeyNotOnlyTheWorldsAndWritesNothingOnABadOne) {
  const fs::path out = fs::path(::testing::TempDir()) / "world_verb_keys";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"{ kind: box, length_m: 12, lenght_m: 3 }", "world.lenght_m"},  // a typo in the world section itself
      {"{ kind: box }\nradr: { preset: hugin_a3 }", "radr"},            // an unknown section
      {"{ kind: box }\nradar: { preset: hugin_a3, rate_hz: -5 }", "radar.rate_hz"},  // a bad radar value
      {"{ kind: box }\nodometry: { ekf: { bogus_gain: 1 } }", "odometry.ekf.bogus_gain"},
      {"{ kind: box }\nsim: { window_s: 0 }", "sim.window_s"},
  };
  for (const auto& [world_and_more, key] : bad) {
    fs::remove_all(out);
    const fs::path sc = world_scenario("world_verb_keys.yaml", world_and_more);
    const testing::CliResult r = testing::raydar_cli({"world", sc.string(), "-o", out.string(), "--no-preview"});
    EXPECT_EQ(r.rc, 2) << world_and_more;
    EXPECT_NE(r.err.find(key), std::string::npos) << world_and_more << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << world_and_more;
  }
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".world_verb_keys."), std::string::npos) << e.path();
}

TEST(WorldVerb, NamesTheCheckedSectionsItDoesNotUse) {
  const fs::path out = fs::path(::testing::TempDir()) / "world_verb_unused";
  fs::remove_all(out);
  const fs::path sc = box_scenario("world_verb_unused.yaml", "vehicle: { preset: kinematic }\nradar: { preset: ideal }\n");
  const testing::CliResult r = testing::raydar_cli({"world", sc.string(), "-o", out.string(), "--no-preview"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.err.find("not used by `raydar world`"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vehicle, radar"), std::string::npos) << r.err;
  fs::remove_all(out);
}

TEST(WorldVerb, AnOutputWithATrailingSlashIsTheFolderItself) {
  const fs::path root = fs::path(::testing::TempDir()) / "world_verb_slash";
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path sc = box_scenario("world_verb_slash.yaml", "");
  for (const std::string& suffix : {"/", "//", "/./"}) {
    fs::remove_all(root / "out");
    const testing::CliResult r =
        testing::raydar_cli({"world", sc.string(), "-o", (root / "out").string() + suffix, "--no-preview"});
    ASSERT_EQ(r.rc, 0) << suffix << ": " << r.err;
    EXPECT_TRUE(fs::is_regular_file(root / "out" / "world.json")) << suffix;
    for (const auto& e : fs::directory_iterator(root)) EXPECT_EQ(e.path().filename(), "out") << suffix;
    // And again with --force: the existing folder is replaced, not refused or doubled.
    EXPECT_EQ(testing::raydar_cli({"world", sc.string(), "-o", (root / "out").string() + suffix, "--no-preview", "--force"}).rc, 0);
  }
  fs::remove_all(root);
}

}  // namespace
}  // namespace raydar
