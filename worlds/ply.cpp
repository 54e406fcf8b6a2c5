#include "worlds/ply.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sim/error.hpp"

namespace raydar {

static_assert(std::endian::native == std::endian::little, "the PLY writer assumes a little-endian host");

void write_mesh_ply(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw DataError(path + ": cannot open for writing");
  out << "ply\nformat binary_little_endian 1.0\ncomment raydar world mesh; face material = index into materials.csv\n"
      << "element vertex " << m.vertex_count() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.triangle_count() << "\nproperty list uchar uint vertex_indices\nproperty ushort material\n"
      << "end_header\n";
  out.write(reinterpret_cast<const char*>(m.vertices.data()), static_cast<std::streamsize>(m.vertices.size() * sizeof(float)));
  // One face record: count (1 byte) + 3 indices (12 bytes) + material (2 bytes), packed.
  std::vector<char> buf(15 * m.triangle_count());
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    char* r = buf.data() + 15 * t;
    r[0] = 3;
    std::memcpy(r + 1, &m.indices[3 * t], 12);
    std::memcpy(r + 13, &m.material[t], 2);
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!out) throw DataError(path + ": write failed");
}

TriangleMesh read_mesh_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(path + ": cannot open");
  std::string line;
  std::size_t nv = 0, nf = 0;
  bool format_ok = false;
  while (std::getline(in, line)) {
    if (line == "end_header") break;
    std::istringstream ls(line);
    std::string a, b;
    ls >> a >> b;
    if (a == "format") format_ok = b == "binary_little_endian";
    if (a == "element" && b == "vertex") ls >> nv;
    if (a == "element" && b == "face") ls >> nf;
  }
  if (!format_ok || line != "end_header") throw DataError(path + ": not a binary little-endian PLY");
  TriangleMesh m;
  m.vertices.resize(3 * nv);
  in.read(reinterpret_cast<char*>(m.vertices.data()), static_cast<std::streamsize>(m.vertices.size() * sizeof(float)));
  std::vector<char> buf(15 * nf);
  in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
  if (!in) throw DataError(path + ": truncated");
  m.indices.resize(3 * nf);
  m.material.resize(nf);
  for (std::size_t t = 0; t < nf; ++t) {
    const char* r = buf.data() + 15 * t;
    if (r[0] != 3) throw DataError(path + ": face " + std::to_string(t) + " is not a triangle");
    std::memcpy(&m.indices[3 * t], r + 1, 12);
    std::memcpy(&m.material[t], r + 13, 2);
  }
  return m;
}

}  // namespace raydar
