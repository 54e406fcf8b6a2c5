#pragma once
// Single-precision pre-filter of squared distances for the exact neighbour searches (the cloud's
// own k nearest, odometry/cloud_knn.cpp; the scan-realism diagnostic, sensors/scan_realism.cpp).
// A block of candidates is kept as float offsets from a centre o, one array per axis, so a query's
// squared distances to all of them run four lanes at a time; a rigorous bound on their rounding
// tells which candidates cannot be in the exact (double) answer, and only the others go on to the
// exact selection, so the answer is the exact one by construction.
//
// With B ≥ every |p_a − o_a| of the block and of the query and u = 2⁻²⁴, a float squared distance
// f differs from the exact double one d by at most 85·u·B²: the offsets and their difference are
// off by ≤ 4uB per axis, each square by ≤ 20uB², the two float additions by ≤ 24uB² (d itself is
// within 2⁻⁵³-relative of the real value). kFloatSlack covers 128·u·B²; the floor covers
// underflow. So d ≤ t implies f ≤ t + slack, and f ≤ t implies d ≤ t + slack.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/types.hpp"

namespace raydar {

constexpr double kFloatSlack = 0x1p-17;
constexpr double kFloatFloor_m2 = 0x1p-100;

// The float offsets of a block of points from a centre, and the bound on their rounding.
struct FloatOffsets {
  std::vector<float> x, y, z;
  double bound_m = 0.0;  // B: ≥ every |p_a − o_a| of the points (and the bound given)
  double slack_m2 = 0.0;  // bound on |f − d| for any two points within B of o on every axis

  // The offsets of points[0, n) from o. B covers them and `bound_m` (a bound on the queries' own
  // offsets, when the queries are not among the points).
  void assign(const Vec3* points, std::size_t n, const Vec3& o, double bound = 0.0) {
    x.resize(n);
    y.resize(n);
    z.resize(n);
    double B = bound;
    for (std::size_t m = 0; m < n; ++m) {
      const Vec3 d = points[m] - o;
      B = std::max(B, d.cwiseAbs().maxCoeff());
      x[m] = static_cast<float>(d.x());
      y[m] = static_cast<float>(d.y());
      z[m] = static_cast<float>(d.z());
    }
    bound_m = B;
    slack_m2 = kFloatSlack * B * B + kFloatFloor_m2;
  }
  std::size_t size() const { return x.size(); }
  // f[m]: the float squared distance of point m to the offset (qx, qy, qz).
  void squared_distances(float qx, float qy, float qz, std::vector<float>& f) const {
    const std::size_t n = x.size();
    f.resize(n);
    for (std::size_t m = 0; m < n; ++m) {
      const float ex = x[m] - qx, ey = y[m] - qy, ez = z[m] - qz;
      f[m] = ex * ex + ey * ey + ez * ez;
    }
  }
};

// The m with f[m] ≤ keep, in ascending m, into out (resized to the block; returns how many):
// compacted without a branch (whether a candidate passes is about random).
inline std::size_t compact_within(const std::vector<float>& f, float keep, std::vector<std::uint32_t>& out) {
  std::size_t ns = 0;
  out.resize(f.size());
  for (std::size_t m = 0; m < f.size(); ++m) {
    out[ns] = static_cast<std::uint32_t>(m);
    ns += f[m] <= keep;
  }
  return ns;
}

// A counting sort of items[0, n) into kFloatBuckets buckets of f[item] over [0, top] (f ≤ top for
// every item): place(position, item) is called once per item, the positions of bucket b before
// those of bucket b + 1 (within a bucket, in the items' order). Returns the buckets' ends: bucket b
// holds positions [b ? end[b − 1] : 0, end[b]). An insertion sort of the items as they come costs
// a mispredicted branch per element; pre-ordered by f it only swaps pairs that share a bucket or
// lie within the slack.
constexpr std::uint32_t kFloatBuckets = 64;
template <class Place>
std::array<std::uint32_t, kFloatBuckets + 1> bucket_order(const std::vector<float>& f, const std::uint32_t* items, std::size_t n,
                                                          float top, std::vector<std::uint32_t>& bucket, Place&& place) {
  std::array<std::uint32_t, kFloatBuckets + 1> start{};
  const float scale = static_cast<float>(kFloatBuckets) / top;
  bucket.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    bucket[i] = std::min(static_cast<std::uint32_t>(f[items[i]] * scale), kFloatBuckets - 1);
    ++start[bucket[i] + 1];
  }
  for (std::uint32_t u = 1; u < kFloatBuckets; ++u) start[u] += start[u - 1];
  for (std::size_t i = 0; i < n; ++i) place(start[bucket[i]]++, items[i]);
  return start;
}

}  // namespace raydar
