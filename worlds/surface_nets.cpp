#include "worlds/surface_nets.hpp"

#include <array>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <unordered_map>

#include "worlds/mesh_builder.hpp"

namespace raydar {
namespace {

constexpr int kB = 8;            // cells per block edge
constexpr int kS = kB + 1;       // samples per block edge
constexpr std::int64_t kOff = 1 << 20;

struct Block {
  std::int64_t bi, bj, bk;
  std::vector<float> f;          // kS³ samples
  std::vector<std::int32_t> v;   // kB³ cell vertices (-1: none)
  bool surface = false;
};

inline std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>(i + kOff) << 42) | (static_cast<std::uint64_t>(j + kOff) << 21) |
         static_cast<std::uint64_t>(k + kOff);
}

inline std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

class Mesher {
 public:
  Mesher(const BlockField& field, const SurfaceNetsParams& p, std::uint16_t mat, TriangleMesh& mesh)
      : field_(field), h_(p.voxel_m), mat_(mat), mesh_(mesh), b_(mesh) {}

  Vec3 lattice(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return Vec3(static_cast<double>(i) * h_, static_cast<double>(j) * h_, static_cast<double>(k) * h_);
  }

  void sample(const Vec3& lo, const Vec3& hi, const std::vector<Vec3>& pts, std::vector<float>& out) {
    out.resize(pts.size());
    field_(lo, hi, pts, out);
    stats.samples += pts.size();
  }

  // Creates (samples, finds cell vertices) block (bi,bj,bk) if it does not exist yet.
  std::size_t ensure(std::int64_t bi, std::int64_t bj, std::int64_t bk) {
    const std::uint64_t kk = key(bi, bj, bk);
    auto it = index_.find(kk);
    if (it != index_.end()) return it->second;
    Block blk{bi, bj, bk, {}, std::vector<std::int32_t>(kB * kB * kB, -1), false};
    pts_.clear();
    for (int a = 0; a < kS; ++a)
      for (int b = 0; b < kS; ++b)
        for (int c = 0; c < kS; ++c) pts_.push_back(lattice(bi * kB + a, bj * kB + b, bk * kB + c));
    sample(lattice(bi * kB, bj * kB, bk * kB), lattice(bi * kB + kB, bj * kB + kB, bk * kB + kB), pts_, blk.f);
    make_vertices(blk);
    const std::size_t idx = blocks_.size();
    blocks_.push_back(std::move(blk));
    index_.emplace(kk, idx);
    queue_.push_back(idx);
    ++stats.blocks;
    return idx;
  }

  void make_vertices(Block& blk) {
    auto F = [&](int a, int b, int c) { return blk.f[(a * kS + b) * kS + c]; };
    static const int corner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
    static const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (int a = 0; a < kB; ++a)
      for (int b = 0; b < kB; ++b)
        for (int c = 0; c < kB; ++c) {
          float v[8];
          int neg = 0;
          for (int q = 0; q < 8; ++q) {
            v[q] = F(a + corner[q][0], b + corner[q][1], c + corner[q][2]);
            neg += v[q] < 0.0f;
          }
          if (neg == 0 || neg == 8) continue;
          Vec3 sum = Vec3::Zero();
          int n = 0;
          for (const auto& e : edges) {
            const float f0 = v[e[0]], f1 = v[e[1]];
            if ((f0 < 0.0f) == (f1 < 0.0f)) continue;
            const double t = f0 / (static_cast<double>(f0) - f1);
            for (int d = 0; d < 3; ++d) sum[d] += corner[e[0]][d] + t * (corner[e[1]][d] - corner[e[0]][d]);
            ++n;
          }
          const Vec3 local = sum / n;
          const Vec3 p = lattice(blk.bi * kB + a, blk.bj * kB + b, blk.bk * kB + c) + local * h_;
          blk.v[(a * kB + b) * kB + c] = static_cast<std::int32_t>(b_.vertex(p));
          blk.surface = true;
        }
  }

  // Cell vertex by global cell index; creates the block if needed.
  std::uint32_t cell_vertex(std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::int64_t bi = floor_div(i, kB), bj = floor_div(j, kB), bk = floor_div(k, kB);
    const std::size_t idx = ensure(bi, bj, bk);
    const Block& blk = blocks_[idx];
    const std::int32_t v = blk.v[((i - bi * kB) * kB + (j - bj * kB)) * kB + (k - bk * kB)];
    if (v < 0) throw std::logic_error("surface_nets: crossed edge without a cell vertex");
    return static_cast<std::uint32_t>(v);
  }

  // Makes sure every face neighbour that shares surface cells exists, then emits the quads of
  // the block's own edges.
  void process(std::size_t idx) {
    if (!blocks_[idx].surface) return;
    const std::int64_t bi = blocks_[idx].bi, bj = blocks_[idx].bj, bk = blocks_[idx].bk;
    bool face[6] = {false, false, false, false, false, false};
    for (int a = 0; a < kB; ++a)
      for (int b = 0; b < kB; ++b)
        for (int c = 0; c < kB; ++c) {
          if (blocks_[idx].v[(a * kB + b) * kB + c] < 0) continue;
          face[0] |= a == 0; face[1] |= a == kB - 1;
          face[2] |= b == 0; face[3] |= b == kB - 1;
          face[4] |= c == 0; face[5] |= c == kB - 1;
        }
    if (face[0]) ensure(bi - 1, bj, bk);
    if (face[1]) ensure(bi + 1, bj, bk);
    if (face[2]) ensure(bi, bj - 1, bk);
    if (face[3]) ensure(bi, bj + 1, bk);
    if (face[4]) ensure(bi, bj, bk - 1);
    if (face[5]) ensure(bi, bj, bk + 1);
    for (int a = 0; a < kB; ++a)
      for (int b = 0; b < kB; ++b)
        for (int c = 0; c < kB; ++c) {
          const int P[3] = {a, b, c};
          const float f0 = blocks_[idx].f[(a * kS + b) * kS + c];
          for (int ax = 0; ax < 3; ++ax) {
            int Q[3] = {a, b, c};
            Q[ax] += 1;
            const float f1 = blocks_[idx].f[(Q[0] * kS + Q[1]) * kS + Q[2]];
            if ((f0 < 0.0f) == (f1 < 0.0f)) continue;
            const int u = (ax + 1) % 3, w = (ax + 2) % 3;
            std::int64_t g[3] = {bi * kB + P[0], bj * kB + P[1], bk * kB + P[2]};
            std::uint32_t q[4];
            // Cells around the edge, counter-clockwise seen from +ax (u × w = ax).
            static const int off[4][2] = {{-1, -1}, {0, -1}, {0, 0}, {-1, 0}};
            for (int m = 0; m < 4; ++m) {
              std::int64_t cc[3] = {g[0], g[1], g[2]};
              cc[u] += off[m][0];
              cc[w] += off[m][1];
              q[m] = cell_vertex(cc[0], cc[1], cc[2]);
            }
            // Normal toward free space: +ax when the far end is free.
            const bool plus = f1 < 0.0f;
            if (!plus) std::swap(q[1], q[3]);
            // Split along the shorter diagonal.
            const Vec3 p0 = vtx(q[0]), p1 = vtx(q[1]), p2 = vtx(q[2]), p3 = vtx(q[3]);
            if ((p0 - p2).squaredNorm() <= (p1 - p3).squaredNorm()) {
              b_.tri(q[0], q[1], q[2], mat_);
              b_.tri(q[0], q[2], q[3], mat_);
            } else {
              b_.tri(q[0], q[1], q[3], mat_);
              b_.tri(q[1], q[2], q[3], mat_);
            }
          }
        }
  }

  Vec3 vtx(std::uint32_t i) const {
    return Vec3(mesh_.vertices[3 * i], mesh_.vertices[3 * i + 1], mesh_.vertices[3 * i + 2]);
  }

  void run(const SurfaceNetsParams& p) {
    const double bs = kB * h_;
    for (const Vec3& s : p.seeds)
      ensure(static_cast<std::int64_t>(std::floor(s.x() / bs)), static_cast<std::int64_t>(std::floor(s.y() / bs)),
             static_cast<std::int64_t>(std::floor(s.z() / bs)));
    if (!p.seeds.empty()) {
      drain();
      return;
    }
    const auto lo_i = static_cast<std::int64_t>(std::floor(p.bounds_lo.x() / bs)), hi_i = static_cast<std::int64_t>(std::floor(p.bounds_hi.x() / bs));
    const auto lo_j = static_cast<std::int64_t>(std::floor(p.bounds_lo.y() / bs)), hi_j = static_cast<std::int64_t>(std::floor(p.bounds_hi.y() / bs));
    const auto lo_k = static_cast<std::int64_t>(std::floor(p.bounds_lo.z() / bs)), hi_k = static_cast<std::int64_t>(std::floor(p.bounds_hi.z() / bs));
    std::vector<Vec3> one(1);
    std::vector<float> val(1);
    for (std::int64_t i = lo_i; i <= hi_i; ++i)
      for (std::int64_t j = lo_j; j <= hi_j; ++j)
        for (std::int64_t k = lo_k; k <= hi_k; ++k) {
          const Vec3 lo = lattice(i * kB, j * kB, k * kB), hi = lattice(i * kB + kB, j * kB + kB, k * kB + kB);
          one[0] = 0.5 * (lo + hi);
          sample(lo, hi, one, val);
          if (std::abs(val[0]) <= p.activate_m) ensure(i, j, k);
        }
    drain();
  }

  void drain() {
    while (!queue_.empty()) {
      const std::size_t idx = queue_.front();
      queue_.pop_front();
      process(idx);
    }
  }

  SurfaceNetsStats stats;

 private:
  const BlockField& field_;
  double h_;
  std::uint16_t mat_;
  TriangleMesh& mesh_;
  MeshBuilder b_;
  std::vector<Block> blocks_;
  std::unordered_map<std::uint64_t, std::size_t> index_;
  std::deque<std::size_t> queue_;
  std::vector<Vec3> pts_;
};

}  // namespace

SurfaceNetsStats surface_nets(const BlockField& field, const SurfaceNetsParams& p, std::uint16_t material, TriangleMesh& mesh) {
  Mesher m(field, p, material, mesh);
  m.run(p);
  return m.stats;
}

}  // namespace raydar
