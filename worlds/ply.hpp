#pragma once
// Binary little-endian PLY of a world mesh: vertex x y z (float32) and face vertex_indices
// (uchar count, uint32 indices) with a `material` (uint16) property per face — readable by
// Open3D, MeshLab, CloudCompare and numpy (plyfile).
#include <string>

#include "worlds/world.hpp"

namespace raydar {

// Throws DataError if the file cannot be written.
void write_mesh_ply(const std::string& path, const TriangleMesh& mesh);
// Reads a file written by write_mesh_ply (used by tests and tools); throws DataError otherwise.
TriangleMesh read_mesh_ply(const std::string& path);

}  // namespace raydar
