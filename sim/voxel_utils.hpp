#pragma once
// The voxel grid every scan matcher shares (KISS-ICP's VoxelUtils), and the radar's scan-realism
// diagnostic with them: a point's integer voxel coordinates, their packed 64-bit key and its hash,
// and the "sort by key, group the runs" walk that gives each occupied voxel's points in a fixed
// order (voxel-grid downsampling, the NDT Gaussian map, the neighbour grids). Results depend only on
// the points, never on hash-table layout.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sim/types.hpp"

namespace raydar {

using VoxelCoord = Eigen::Matrix<std::int64_t, 3, 1>;

// ⌊p / size⌋ per axis, from the inverse voxel size.
inline VoxelCoord voxel_of(const Vec3& p, double inv_size) {
  return VoxelCoord(static_cast<std::int64_t>(std::floor(p.x() * inv_size)), static_cast<std::int64_t>(std::floor(p.y() * inv_size)),
                    static_cast<std::int64_t>(std::floor(p.z() * inv_size)));
}

// Integer voxel coordinates packed into 64 bits (21 bits per axis, offset so negatives pack):
// covers ±2²⁰ voxels per axis, i.e. ±105 km at 0.1 m.
inline std::uint64_t voxel_key(const VoxelCoord& c) {
  constexpr std::int64_t kOffset = std::int64_t{1} << 20;
  constexpr std::uint64_t kMask = (std::uint64_t{1} << 21) - 1;
  return ((static_cast<std::uint64_t>(c.x() + kOffset) & kMask) << 42) |
         ((static_cast<std::uint64_t>(c.y() + kOffset) & kMask) << 21) | (static_cast<std::uint64_t>(c.z() + kOffset) & kMask);
}

// The 27 voxels around c, c itself first, then the other 26 in (dx, dy, dz) order: a search that
// can stop early (visit returns true) usually stops in c. Returns whether a visit stopped it.
template <class Visit>
bool for_each_voxel_around(const VoxelCoord& c, Visit&& visit) {
  if (visit(c)) return true;
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        if ((dx != 0 || dy != 0 || dz != 0) && visit(VoxelCoord(c + VoxelCoord(dx, dy, dz)))) return true;
  return false;
}

// A hash for packed voxel keys (the packed bits are very regular; mix them before bucketing).
struct VoxelKeyHash {
  std::size_t operator()(std::uint64_t k) const noexcept {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
};

// A point's voxel key and its index into the points.
using KeyedPoint = std::pair<std::uint64_t, std::uint32_t>;

// Sorts by key, stably: equal keys keep their order, so keyed points made in ascending index come
// out exactly as std::sort on (key, index) would give them. LSD radix sort, 8 bits per pass, all
// eight histograms in one pass over the keys; a byte every key shares costs no pass (the keys of a
// scan vary in 2 of the 3 bytes of each 21-bit axis). No comparison, so no mispredicted branch.
inline void sort_by_voxel_key(std::vector<KeyedPoint>& a) {
  if (a.size() < 2) return;
  std::array<std::array<std::uint32_t, 256>, 8> count{};
  for (const KeyedPoint& e : a)
    for (int b = 0; b < 8; ++b) ++count[static_cast<std::size_t>(b)][(e.first >> (8 * b)) & 0xff];
  std::vector<KeyedPoint> tmp(a.size());
  for (int b = 0; b < 8; ++b) {
    std::array<std::uint32_t, 256>& c = count[static_cast<std::size_t>(b)];
    if (c[(a.front().first >> (8 * b)) & 0xff] == a.size()) continue;
    std::uint32_t sum = 0;
    for (std::uint32_t& x : c) sum += std::exchange(x, sum);
    for (const KeyedPoint& e : a) tmp[c[(e.first >> (8 * b)) & 0xff]++] = e;
    a.swap(tmp);
  }
}

// Calls visit(run) once per occupied voxel, in ascending key order; `run` is a non-empty span of
// that voxel's points, in ascending index order (so sums over it are repeatable).
template <class Visit>
void for_each_voxel(const std::vector<Vec3>& points, double inv_size, Visit&& visit) {
  std::vector<KeyedPoint> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keyed[i] = {voxel_key(voxel_of(points[i], inv_size)), static_cast<std::uint32_t>(i)};
  sort_by_voxel_key(keyed);
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) ++j;
    visit(std::span<const KeyedPoint>(keyed.data() + i, j - i));
    i = j;
  }
}

}  // namespace raydar
