// `raydar world`: writes the mesh, tables, summary and previews atomically; refuses to overwrite
// without --force; a bad key leaves no output folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <png.h>

#include "app/cli/verbs.hpp"
#include "worlds/ply.hpp"

namespace raydar {
namespace {

namespace fs = std::filesystem;

int cli(std::vector<std::string> args) {
  args.insert(args.begin(), "raydar");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  return cli::run(static_cast<int>(argv.size()), argv.data());
}

fs::path scenario(const std::string& name, const std::string& world) {
  const fs::path p = fs::path(::testing::TempDir()) / name;
  std::ofstream(p) << "name: t\nseed: 3\nworld: " << world << "\n";
  return p;
}

TEST(WorldVerb, WritesMeshRouteMaterialsSummaryAndPreviews) {
  const fs::path out = fs::path(::testing::TempDir()) / "world_verb_box";
  fs::remove_all(out);
  const fs::path sc = scenario("world_verb_box.yaml", "{ kind: box, length_m: 12 }");
  ASSERT_EQ(cli({"world", sc.string(), "-o", out.string(), "--width", "160"}), 0);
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
  EXPECT_EQ(cli({"world", sc.string(), "-o", out.string(), "--no-preview"}), 2);
  EXPECT_EQ(cli({"world", sc.string(), "-o", out.string(), "--no-preview", "--force"}), 0);
  EXPECT_FALSE(fs::exists(out / "preview_top.png"));
  fs::remove_all(out);
}

TEST(WorldVerb, BadParameterExitsWithUsageErrorAndWritesNothing) {
  const fs::path out = fs::path(::testing::TempDir()) / "world_verb_bad";
  fs::remove_all(out);
  const fs::path sc = scenario("world_verb_bad.yaml", "{ kind: box, floor_material: lava }");
  EXPECT_EQ(cli({"world", sc.string(), "-o", out.string()}), 2);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".tmp-world"));
}

}  // namespace
}  // namespace raydar
