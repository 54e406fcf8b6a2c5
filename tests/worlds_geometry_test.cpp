// Building blocks: fillet paths, value noise, surface nets, closed primitives, the PLY round trip.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "worlds/mesh_builder.hpp"
#include "worlds/noise.hpp"
#include "worlds/ply.hpp"
#include "worlds/route_builder.hpp"
#include "worlds/surface_nets.hpp"

namespace raydar {
namespace {

// Signed volume by the divergence theorem: Σ (a · (b × c)) / 6; positive when normals point out.
double signed_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    v += triangle_vertex(m, t, 0).dot(triangle_vertex(m, t, 1).cross(triangle_vertex(m, t, 2))) / 6.0;
  return v;
}

// Every undirected edge is used exactly twice, once in each direction: a closed, consistently
// oriented surface.
bool closed_and_oriented(const TriangleMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) ++directed[{m.indices[3 * t + k], m.indices[3 * t + (k + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    if (n != 1) return false;
    const auto it = directed.find({e.second, e.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}

TEST(FilletPath, LTurnHasTheArcLengthAndStaysOnTheCircle) {
  const std::vector<Eigen::Vector2d> c{{0, 0}, {10, 0}, {10, 10}};
  const auto path = fillet_path(c, {0, 2.0, 0}, 0.05);
  // Two legs of 10 m lose the 2 m tangents, the quarter circle of radius 2 adds π.
  EXPECT_NEAR(path.back().s_m, 20.0 - 4.0 + M_PI, 1e-9);
  EXPECT_NEAR((path.back().xy - Eigen::Vector2d(10, 10)).norm(), 0.0, 1e-12);
  for (const PathSample& s : path)
    if (s.corner == 1) {
      EXPECT_NEAR((s.xy - Eigen::Vector2d(8, 2)).norm(), 2.0, 1e-9);
      EXPECT_NEAR(s.curvature, 0.5, 1e-12);
    }
  for (std::size_t i = 1; i < path.size(); ++i) EXPECT_LE((path[i].xy - path[i - 1].xy).norm(), 0.05 + 1e-9);
}

TEST(ValueNoise, DeterministicBoundedContinuousAndSeeded) {
  FbmParams p;
  double max_step = 0.0, differ = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double x = 0.37 * i, y = -0.11 * i, z = 0.05 * i;
    const double a = fbm3(42, x, y, z, p);
    EXPECT_EQ(a, fbm3(42, x, y, z, p));
    EXPECT_LE(std::abs(a), 1.0);
    EXPECT_LE(std::abs(value_noise2(42, x, y)), 1.0);
    max_step = std::max(max_step, std::abs(fbm3(42, x + 1e-3, y, z, p) - a));
    differ = std::max(differ, std::abs(a - fbm3(43, x, y, z, p)));
  }
  EXPECT_LT(max_step, 5e-3);  // C¹ noise: a 1 mm step changes it by ≪ its range
  EXPECT_GT(differ, 0.3);
}

TEST(SurfaceNets, SphericalCavityIsClosedWithNormalsIntoTheCavity) {
  const double R = 2.0;
  // Free space (negative) inside the sphere, solid outside.
  const BlockField f = [&](const Vec3&, const Vec3&, const std::vector<Vec3>& pts, std::vector<float>& out) {
    for (std::size_t i = 0; i < pts.size(); ++i) out[i] = static_cast<float>(std::min(R - (pts[i] - Vec3(0.1, 0.2, 0.3)).norm(), 3.0) * -1.0);
  };
  SurfaceNetsParams p;
  p.voxel_m = 0.2;
  p.seeds = {Vec3(0.1 + R, 0.2, 0.3)};
  TriangleMesh m;
  surface_nets(f, p, 7, m);
  ASSERT_GT(m.triangle_count(), 500u);
  EXPECT_TRUE(closed_and_oriented(m));
  // Normals into the cavity: the enclosed volume comes out negative, close to the sphere's.
  EXPECT_NEAR(-signed_volume(m), 4.0 / 3.0 * M_PI * R * R * R, 0.05 * 4.0 / 3.0 * M_PI * R * R * R);
  for (std::size_t i = 0; i < m.vertex_count(); ++i)
    EXPECT_NEAR((Vec3(m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]) - Vec3(0.1, 0.2, 0.3)).norm(), R, p.voxel_m);
  EXPECT_EQ(m.material.front(), 7);
}

TEST(MeshBuilder, PrimitivesAreClosedWithOutwardNormalsAndTheRightVolume) {
  TriangleMesh box, cyl, ell;
  MeshBuilder(box).box(make_iso(Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())), Vec3(1, 2, 3)), Vec3(1, 2, 0.5), 0);
  MeshBuilder(cyl).cylinder(make_iso(Quat::Identity(), Vec3(0, 0, 1)), 1.0, 2.0, 64, 0);
  MeshBuilder(ell).ellipsoid(Iso3::Identity(), Vec3(1, 2, 3), 64, 0);
  EXPECT_TRUE(closed_and_oriented(box));
  EXPECT_TRUE(closed_and_oriented(cyl));
  EXPECT_TRUE(closed_and_oriented(ell));
  EXPECT_NEAR(signed_volume(box), 8.0, 1e-5);  // float vertices
  EXPECT_NEAR(signed_volume(cyl), M_PI * 2.0, 0.02 * M_PI * 2.0);
  EXPECT_NEAR(signed_volume(ell), 4.0 / 3.0 * M_PI * 6.0, 0.03 * 4.0 / 3.0 * M_PI * 6.0);
}

TEST(MeshPly, RoundTripIsBitExactAndDeclaresTheMaterialProperty) {
  TriangleMesh m;
  MeshBuilder b(m);
  b.box(Vec3(0, 0, 0), Vec3(1, 2, 3), 4);
  b.cylinder(Iso3::Identity(), 0.5, 1.0, 12, 9);
  const std::string path = ::testing::TempDir() + "worlds_ply_roundtrip.ply";
  write_mesh_ply(path, m);
  const TriangleMesh back = read_mesh_ply(path);
  EXPECT_EQ(mesh_hash(back), mesh_hash(m));
  std::ifstream in(path, std::ios::binary);
  std::string header((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  header = header.substr(0, header.find("end_header"));
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("property ushort material"), std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(m.triangle_count())), std::string::npos);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace raydar
