#pragma once
// Meshes the zero set of a signed distance field with surface nets (one vertex per lattice cell
// that the surface crosses, one quad per crossed lattice edge). The lattice is sparse: only
// blocks near the surface are sampled. Negative values are free space, positive are solid; the
// output is closed and its normals face the negative side.
#include <cstdint>
#include <functional>
#include <vector>

#include "sim/types.hpp"
#include "worlds/world.hpp"

namespace raydar {

// The field, evaluated for one block: fill out[i] for the points given. `block_lo`/`block_hi`
// bound the block so the field can pick its nearby primitives once per block. Must be a pure
// function of position (blocks share their face points).
using BlockField = std::function<void(const Vec3& block_lo, const Vec3& block_hi, const std::vector<Vec3>& points,
                                      std::vector<float>& out)>;

struct SurfaceNetsParams {
  double voxel_m = 0.3;
  Vec3 bounds_lo = Vec3::Zero(), bounds_hi = Vec3::Zero();  // region to search for the surface
  double activate_m = 3.0;  // a block is sampled when |f(centre)| ≤ this (the mesher then follows the surface)
  // Points on or near the surface (one per connected part is enough): when given, the mesher
  // starts from the blocks holding them instead of scanning the bounds, and follows the surface.
  std::vector<Vec3> seeds;
};

struct SurfaceNetsStats {
  std::size_t blocks = 0;
  std::size_t samples = 0;
};

// Appends triangles (material `material`) to `mesh`.
SurfaceNetsStats surface_nets(const BlockField& field, const SurfaceNetsParams& p, std::uint16_t material, TriangleMesh& mesh);

}  // namespace raydar
