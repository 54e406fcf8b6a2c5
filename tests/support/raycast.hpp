#pragma once
// Test helper: a small BVH ray caster over a TriangleMesh (median split, Möller–Trumbore), so the
// worlds tests check geometry independently of the radar's Embree scene.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <vector>

#include "worlds/world.hpp"

namespace raydar::test {

struct Hit {
  bool hit = false;
  double t = std::numeric_limits<double>::infinity();
  std::size_t tri = 0;
};

class RayCaster {
 public:
  explicit RayCaster(const TriangleMesh& m) : m_(m) {
    const std::size_t n = m.triangle_count();
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    lo_.resize(n);
    hi_.resize(n);
    c_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
      const Eigen::Vector3f a = v(t, 0), b = v(t, 1), c = v(t, 2);
      lo_[t] = a.cwiseMin(b).cwiseMin(c);
      hi_[t] = a.cwiseMax(b).cwiseMax(c);
      c_[t] = (a + b + c) / 3.0f;
    }
    nodes_.reserve(2 * n / 4 + 2);
    build(0, n);
  }

  Hit cast(const Vec3& o, const Vec3& d, double t_max = std::numeric_limits<double>::infinity()) const {
    Hit h;
    h.t = t_max;
    const Eigen::Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
    std::vector<std::uint32_t> stack{0};
    while (!stack.empty()) {
      const Node& nd = nodes_[stack.back()];
      stack.pop_back();
      if (!box_hit(nd, o, inv, h.t)) continue;
      if (nd.count > 0) {
        for (std::uint32_t i = nd.first; i < nd.first + nd.count; ++i) tri_hit(order_[i], o, d, h);
      } else {
        stack.push_back(nd.first);
        stack.push_back(nd.first + 1);
      }
    }
    return h;
  }

  Vec3 normal(std::size_t t) const {
    const Eigen::Vector3d a = v(t, 0).cast<double>(), b = v(t, 1).cast<double>(), c = v(t, 2).cast<double>();
    return (b - a).cross(c - a).normalized();
  }

 private:
  struct Node {
    Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
    std::uint32_t first = 0, count = 0;  // leaf: triangles [first, first+count); inner: children first, first+1
  };

  Eigen::Vector3f v(std::size_t t, int k) const {
    const std::uint32_t i = m_.indices[3 * t + k];
    return Eigen::Vector3f(m_.vertices[3 * i], m_.vertices[3 * i + 1], m_.vertices[3 * i + 2]);
  }

  std::uint32_t build(std::size_t b, std::size_t e) {
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
    Eigen::Vector3f clo = lo, chi = hi;
    for (std::size_t i = b; i < e; ++i) {
      lo = lo.cwiseMin(lo_[order_[i]]);
      hi = hi.cwiseMax(hi_[order_[i]]);
      clo = clo.cwiseMin(c_[order_[i]]);
      chi = chi.cwiseMax(c_[order_[i]]);
    }
    nodes_[id].lo = lo;
    nodes_[id].hi = hi;
    if (e - b <= 4) {
      nodes_[id].first = static_cast<std::uint32_t>(b);
      nodes_[id].count = static_cast<std::uint32_t>(e - b);
      return id;
    }
    int axis = 0;
    const Eigen::Vector3f ext = chi - clo;
    if (ext.y() > ext[axis]) axis = 1;
    if (ext.z() > ext[axis]) axis = 2;
    const std::size_t mid = (b + e) / 2;
    std::nth_element(order_.begin() + static_cast<std::ptrdiff_t>(b), order_.begin() + static_cast<std::ptrdiff_t>(mid),
                     order_.begin() + static_cast<std::ptrdiff_t>(e),
                     [&](std::size_t x, std::size_t y) { return c_[x][axis] < c_[y][axis]; });
    // Children are allocated as a pair so that an inner node only stores the first one.
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    nodes_.push_back({});
    fill(left, b, mid);
    fill(left + 1, mid, e);
    nodes_[id].first = left;
    nodes_[id].count = 0;
    return id;
  }

  void fill(std::uint32_t slot, std::size_t b, std::size_t e) {
    const std::uint32_t built = build(b, e);
    nodes_[slot] = nodes_[built];
  }

  static bool box_hit(const Node& n, const Vec3& o, const Vec3& inv, double t_max) {
    double t0 = 0.0, t1 = t_max;
    for (int k = 0; k < 3; ++k) {
      double a = (n.lo[k] - 1e-4 - o[k]) * inv[k], b = (n.hi[k] + 1e-4 - o[k]) * inv[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return false;
    }
    return true;
  }

  void tri_hit(std::size_t t, const Vec3& o, const Vec3& d, Hit& h) const {
    const Vec3 a = v(t, 0).cast<double>(), b = v(t, 1).cast<double>(), c = v(t, 2).cast<double>();
    const Vec3 e1 = b - a, e2 = c - a, p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-14) return;
    const double inv = 1.0 / det;
    const Vec3 s = o - a;
    const double u = s.dot(p) * inv;
    if (u < -1e-9 || u > 1 + 1e-9) return;
    const Vec3 q = s.cross(e1);
    const double w = d.dot(q) * inv;
    if (w < -1e-9 || u + w > 1 + 1e-9) return;
    const double t_hit = e2.dot(q) * inv;
    if (t_hit > 1e-6 && t_hit < h.t) {
      h.t = t_hit;
      h.hit = true;
      h.tri = t;
    }
  }

  const TriangleMesh& m_;
  std::vector<std::size_t> order_;
  std::vector<Eigen::Vector3f> lo_, hi_, c_;
  std::vector<Node> nodes_;
};

// Directions spread evenly over the sphere (Fibonacci lattice).
inline std::vector<Vec3> sphere_directions(int n) {
  std::vector<Vec3> out;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    out.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  return out;
}

// Unit heading of the route at point i (central difference, in the horizontal plane).
inline Vec3 route_heading(const Route& r, std::size_t i) {
  const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, r.points.size() - 1);
  Vec3 d = r.points[b].p_W - r.points[a].p_W;
  d.z() = 0.0;
  return d.normalized();
}

}  // namespace raydar::test
