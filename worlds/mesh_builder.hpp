#pragma once
// Appends closed primitives to a TriangleMesh. Every primitive is closed and wound counter-clockwise
// seen from outside, so its normals face away from the solid (into free space).
#include <cstdint>

#include "sim/types.hpp"
#include "worlds/world.hpp"

namespace raydar {

class MeshBuilder {
 public:
  explicit MeshBuilder(TriangleMesh& mesh) : m_(mesh) {}

  std::uint32_t vertex(const Vec3& p);
  // Counter-clockwise seen from the side the normal faces.
  void tri(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint16_t material);
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint16_t material);

  // Box of half extents `half` in the frame T_W_O (centre at its origin).
  void box(const Iso3& T_W_O, const Vec3& half, std::uint16_t material);
  // Axis-aligned box from lo to hi.
  void box(const Vec3& lo, const Vec3& hi, std::uint16_t material);
  // Cylinder along the frame's z axis from z = 0 to z = height, capped at both ends.
  void cylinder(const Iso3& T_W_O, double radius, double height, int segments, std::uint16_t material);
  // Truncated cone along z: radius r0 at z = 0, r1 at z = height (r1 may be 0: a cone).
  void frustum(const Iso3& T_W_O, double r0, double r1, double height, int segments, std::uint16_t material);
  // Ellipsoid with semi-axes `radii` (a UV sphere with `segments` around and segments/2 rings).
  void ellipsoid(const Iso3& T_W_O, const Vec3& radii, int segments, std::uint16_t material);
  // A copy of `other` moved by T_W_O.
  void append(const TriangleMesh& other, const Iso3& T_W_O);

 private:
  TriangleMesh& m_;
};

// FNV-1a over vertices, indices and materials: equal meshes hash equal (bit-identical floats).
std::uint64_t mesh_hash(const TriangleMesh& mesh);
// Unit normal of triangle i by its winding (zero for a degenerate triangle).
Vec3 triangle_normal(const TriangleMesh& mesh, std::size_t i);
Vec3 triangle_vertex(const TriangleMesh& mesh, std::size_t tri, int corner);
// Axis-aligned bounds of the vertices.
void mesh_bounds(const TriangleMesh& mesh, Vec3& lo, Vec3& hi);

}  // namespace raydar
