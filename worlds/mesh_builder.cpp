#include "worlds/mesh_builder.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace raydar {

std::uint32_t MeshBuilder::vertex(const Vec3& p) {
  const auto idx = static_cast<std::uint32_t>(m_.vertex_count());
  m_.vertices.push_back(static_cast<float>(p.x()));
  m_.vertices.push_back(static_cast<float>(p.y()));
  m_.vertices.push_back(static_cast<float>(p.z()));
  return idx;
}

void MeshBuilder::tri(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint16_t material) {
  m_.indices.push_back(a);
  m_.indices.push_back(b);
  m_.indices.push_back(c);
  m_.material.push_back(material);
}

void MeshBuilder::quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d, std::uint16_t material) {
  tri(a, b, c, material);
  tri(a, c, d, material);
}

void MeshBuilder::box(const Iso3& T, const Vec3& h, std::uint16_t material) {
  std::uint32_t v[8];
  for (int i = 0; i < 8; ++i) {
    const Vec3 local((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    v[i] = vertex(T * local);
  }
  // Faces wound counter-clockwise seen from outside.
  quad(v[0], v[2], v[3], v[1], material);  // -z
  quad(v[4], v[5], v[7], v[6], material);  // +z
  quad(v[0], v[1], v[5], v[4], material);  // -y
  quad(v[2], v[6], v[7], v[3], material);  // +y
  quad(v[0], v[4], v[6], v[2], material);  // -x
  quad(v[1], v[3], v[7], v[5], material);  // +x
}

void MeshBuilder::box(const Vec3& lo, const Vec3& hi, std::uint16_t material) {
  Iso3 T = Iso3::Identity();
  T.translation() = 0.5 * (lo + hi);
  box(T, 0.5 * (hi - lo), material);
}

void MeshBuilder::cylinder(const Iso3& T, double radius, double height, int segments, std::uint16_t material) {
  frustum(T, radius, radius, height, segments, material);
}

void MeshBuilder::frustum(const Iso3& T, double r0, double r1, double height, int segments, std::uint16_t material) {
  const std::uint32_t base = static_cast<std::uint32_t>(m_.vertex_count());
  const auto n = static_cast<std::uint32_t>(segments);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    vertex(T * Vec3(r0 * std::cos(a), r0 * std::sin(a), 0.0));
  }
  const bool apex = r1 <= 0.0;
  if (apex) {
    vertex(T * Vec3(0.0, 0.0, height));
  } else {
    for (std::uint32_t i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      vertex(T * Vec3(r1 * std::cos(a), r1 * std::sin(a), height));
    }
  }
  const std::uint32_t c0 = vertex(T * Vec3(0.0, 0.0, 0.0));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    tri(c0, base + j, base + i, material);  // bottom cap faces -z
    if (apex) {
      tri(base + i, base + j, base + n, material);
    } else {
      quad(base + i, base + j, base + n + j, base + n + i, material);
    }
  }
  if (!apex) {
    const std::uint32_t c1 = vertex(T * Vec3(0.0, 0.0, height));
    for (std::uint32_t i = 0; i < n; ++i) tri(c1, base + n + i, base + n + (i + 1) % n, material);
  }
}

void MeshBuilder::ellipsoid(const Iso3& T, const Vec3& r, int segments, std::uint16_t material) {
  const auto n = static_cast<std::uint32_t>(segments);
  const std::uint32_t rings = std::max<std::uint32_t>(2, n / 2);
  const std::uint32_t south = vertex(T * Vec3(0.0, 0.0, -r.z()));
  const std::uint32_t base = static_cast<std::uint32_t>(m_.vertex_count());
  for (std::uint32_t k = 1; k < rings; ++k) {
    const double phi = -M_PI / 2 + M_PI * k / rings;
    for (std::uint32_t i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      vertex(T * Vec3(r.x() * std::cos(phi) * std::cos(a), r.y() * std::cos(phi) * std::sin(a), r.z() * std::sin(phi)));
    }
  }
  const std::uint32_t north = vertex(T * Vec3(0.0, 0.0, r.z()));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    tri(south, base + j, base + i, material);
    for (std::uint32_t k = 0; k + 2 < rings; ++k)
      quad(base + k * n + i, base + k * n + j, base + (k + 1) * n + j, base + (k + 1) * n + i, material);
    const std::uint32_t top = base + (rings - 2) * n;
    tri(top + i, top + j, north, material);
  }
}

void MeshBuilder::append(const TriangleMesh& o, const Iso3& T) {
  const auto base = static_cast<std::uint32_t>(m_.vertex_count());
  m_.vertices.reserve(m_.vertices.size() + o.vertices.size());
  for (std::size_t i = 0; i < o.vertex_count(); ++i)
    vertex(T * Vec3(o.vertices[3 * i], o.vertices[3 * i + 1], o.vertices[3 * i + 2]));
  for (std::uint32_t idx : o.indices) m_.indices.push_back(base + idx);
  m_.material.insert(m_.material.end(), o.material.begin(), o.material.end());
}

namespace {
void fnv(std::uint64_t& h, const void* data, std::size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
}
}  // namespace

std::uint64_t mesh_hash(const TriangleMesh& m) {
  std::uint64_t h = 14695981039346656037ull;
  fnv(h, m.vertices.data(), m.vertices.size() * sizeof(float));
  fnv(h, m.indices.data(), m.indices.size() * sizeof(std::uint32_t));
  fnv(h, m.material.data(), m.material.size() * sizeof(std::uint16_t));
  return h;
}

Vec3 triangle_vertex(const TriangleMesh& m, std::size_t tri, int corner) {
  const std::uint32_t v = m.indices[3 * tri + corner];
  return Vec3(m.vertices[3 * v], m.vertices[3 * v + 1], m.vertices[3 * v + 2]);
}

Vec3 triangle_normal(const TriangleMesh& m, std::size_t i) {
  const Vec3 a = triangle_vertex(m, i, 0), b = triangle_vertex(m, i, 1), c = triangle_vertex(m, i, 2);
  const Vec3 n = (b - a).cross(c - a);
  const double len = n.norm();
  return len > 0.0 ? Vec3(n / len) : Vec3(Vec3::Zero());
}

void mesh_bounds(const TriangleMesh& m, Vec3& lo, Vec3& hi) {
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    const Vec3 p(m.vertices[3 * i], m.vertices[3 * i + 1], m.vertices[3 * i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

}  // namespace raydar
