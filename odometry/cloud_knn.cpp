#include "odometry/cloud_knn.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sim/voxel_hash_index.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {

namespace {
// The cloud sorted into voxels: voxel v's points are points[start[v], start[v + 1]), in ascending index.
struct VoxelRuns {
  std::vector<Vec3> points;
  std::vector<std::size_t> ids;
  std::vector<std::uint32_t> start;
  std::vector<VoxelCoord> coord;
  VoxelHashIndex index;  // voxel key → v

  VoxelRuns(const std::vector<Vec3>& cloud, double inv_cell) {
    points.reserve(cloud.size());
    ids.reserve(cloud.size());
    for_each_voxel(cloud, inv_cell, [&](std::span<const KeyedPoint> run) {
      index.insert(run.front().first, static_cast<std::uint32_t>(start.size()));
      start.push_back(static_cast<std::uint32_t>(points.size()));
      coord.push_back(voxel_of(cloud[run.front().second], inv_cell));
      for (const KeyedPoint& kp : run) {
        points.push_back(cloud[kp.second]);
        ids.push_back(kp.second);
      }
    });
    start.push_back(static_cast<std::uint32_t>(points.size()));
  }
  std::size_t voxels() const { return coord.size(); }
};

// Slack on the block's inner radius for the rounding of ⌊p / cell⌋ at voxel faces.
constexpr double kFaceSlack_m = 1e-9;

// Single-precision pre-filter (exact; tests in odometry_knn_test). A block's candidates are kept
// as float offsets from the block's centre o, in one array per axis, so a point's distances to all
// of them run four lanes at a time. With B ≥ every |p_a − o_a| of the block and u = 2⁻²⁴, a float
// squared distance f differs from the exact double one d by at most 85·u·B²: the offsets and their
// difference are off by ≤ 4uB per axis, each square by ≤ 20uB², the two float additions by ≤ 24uB²
// (d itself is within 2⁻⁵³-relative of the real value). kFloatSlack covers 128·u·B²; the floor
// covers underflow. If k candidates have f ≤ t, the exact k-th distance is ≤ t + slack, so every
// candidate of the exact answer has f ≤ t + 2·slack: only those go on to the exact selection.
constexpr double kFloatSlack = 0x1p-17;
constexpr double kFloatFloor_m2 = 0x1p-100;
// The bisection of t stops when at most k + this many candidates have f ≤ t. [modelling choice:
// speed only, measured on mine scans with raydar_bench; the answer does not depend on it]
constexpr std::size_t kSurplus = 8;
// Buckets of the counting sort that pre-orders the survivors by f.
constexpr std::uint32_t kBuckets = 64;

// One voxel's candidates: its own points first, then those of the 26 voxels around it (the order
// does not reach the answer: the selection orders by distance and index).
struct Block {
  std::vector<Vec3> points;
  std::vector<std::size_t> ids;
  std::vector<float> x, y, z;  // offsets from the block's centre
  double slack_m2 = 0.0;       // bound on |f − d| for any two of its points
  float all_m2 = 0.0f;         // bound on every f

  void gather(const VoxelRuns& runs, std::size_t v, double cell_m) {
    points.clear();
    ids.clear();
    const auto add = [&](std::uint32_t u) {
      points.insert(points.end(), runs.points.begin() + runs.start[u], runs.points.begin() + runs.start[u + 1]);
      ids.insert(ids.end(), runs.ids.begin() + runs.start[u], runs.ids.begin() + runs.start[u + 1]);
    };
    for_each_voxel_around(runs.coord[v], [&](const VoxelCoord& c) {
      const std::uint32_t u = runs.index.find(voxel_key(c));
      if (u != VoxelHashIndex::kNone) add(u);
      return false;
    });
    const Vec3 o = (runs.coord[v].cast<double>() + Vec3::Constant(0.5)) * cell_m;
    x.resize(points.size());
    y.resize(points.size());
    z.resize(points.size());
    double B = 0.0;
    for (std::size_t m = 0; m < points.size(); ++m) {
      const Vec3 d = points[m] - o;
      B = std::max(B, d.cwiseAbs().maxCoeff());
      x[m] = static_cast<float>(d.x());
      y[m] = static_cast<float>(d.y());
      z[m] = static_cast<float>(d.z());
    }
    slack_m2 = kFloatSlack * B * B + kFloatFloor_m2;
    all_m2 = static_cast<float>(13.0 * B * B + 2.0 * slack_m2);  // 12B² is the largest real distance
  }
};

// Scratch of one task's selections.
struct Selection {
  std::vector<float> f;
  std::vector<std::uint32_t> survivor, bucket;
  std::vector<std::pair<double, std::size_t>> pick;
};

// The k nearest candidates of block point jq (at q; the block holds ≥ k points) in canonical order,
// into idx/d2. [guess_lo, guess_hi] brackets the expected k-th squared distance and is tried first
// (0, 0: no guess).
void select_k(const Block& b, std::size_t jq, const Vec3& q, std::size_t k, double guess_lo, double guess_hi, Selection& s,
              std::size_t* idx, double* d2) {
  const std::size_t nc = b.points.size();
  s.f.resize(nc);
  const float qx = b.x[jq], qy = b.y[jq], qz = b.z[jq];
  for (std::size_t m = 0; m < nc; ++m) {
    const float ex = b.x[m] - qx, ey = b.y[m] - qy, ez = b.z[m] - qz;
    s.f[m] = ex * ex + ey * ey + ez * ez;
  }
  // A float threshold t with k ≤ #{f ≤ t} ≤ k + kSurplus, bisected with branch-free counts from
  // the caller's bracket (the answer needs only #{f ≤ t} ≥ k, which every accepted probe has).
  float lo = 0.0f, hi = b.all_m2;
  std::size_t c_hi = nc;
  const auto probe = [&](float t) {
    if (!(t > lo && t < hi)) return;
    std::uint32_t c = 0;
    for (std::size_t m = 0; m < nc; ++m) c += s.f[m] <= t;
    if (c >= k) {
      hi = t;
      c_hi = c;
    } else {
      lo = t;
    }
  };
  probe(static_cast<float>(guess_hi));
  probe(static_cast<float>(guess_lo));
  for (int it = 0; it < 12 && c_hi > k + kSurplus; ++it) probe(0.5f * (lo + hi));
  const float keep = static_cast<float>((static_cast<double>(hi) + 2.0 * b.slack_m2) * (1.0 + 1e-6));  // rounded up
  std::size_t ns = 0;
  s.survivor.resize(nc);
  for (std::size_t m = 0; m < nc; ++m) {
    s.survivor[ns] = static_cast<std::uint32_t>(m);
    ns += s.f[m] <= keep;  // branch-free compaction
  }
  // The survivors in exact (distance, index) order. An insertion sort of them as they come costs a
  // mispredicted branch per element, so a counting sort into buckets of f orders them first (f is
  // about uniform: the neighbours within r of a surface point grow as r²); the insertion sort on
  // the exact keys then only swaps pairs that share a bucket or lie within the slack.
  std::array<std::uint32_t, kBuckets + 1> start{};
  const float scale = static_cast<float>(kBuckets) / keep;
  s.bucket.resize(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    s.bucket[i] = std::min(static_cast<std::uint32_t>(s.f[s.survivor[i]] * scale), kBuckets - 1);
    ++start[s.bucket[i] + 1];
  }
  for (std::uint32_t u = 1; u < kBuckets; ++u) start[u] += start[u - 1];
  s.pick.resize(ns);
  for (std::size_t i = 0; i < ns; ++i) {
    const std::uint32_t m = s.survivor[i];
    s.pick[start[s.bucket[i]]++] = {sq_dist(q, b.points[m]), b.ids[m]};
  }
  for (std::size_t i = 1; i < ns; ++i) {
    const auto p = s.pick[i];
    std::size_t j = i;
    for (; j > 0 && p < s.pick[j - 1]; --j) s.pick[j] = s.pick[j - 1];
    s.pick[j] = p;
  }
  for (std::size_t m = 0; m < k; ++m) {
    d2[m] = s.pick[m].first;
    idx[m] = s.pick[m].second;
  }
}
}  // namespace

void for_each_knn(const std::vector<Vec3>& points, const KdTree& tree, std::size_t k, double cell_m, const NeighbourVisit& visit) {
  if (points.empty()) return;
  if (k == 0) {
    for (std::size_t i = 0; i < points.size(); ++i) visit(i, nullptr, 0);
    return;
  }
  const VoxelRuns runs(points, 1.0 / cell_m);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.voxels(), 16), [&](const tbb::blocked_range<std::size_t>& r) {
    Block block;
    Selection sel;
    std::vector<std::size_t> idx(k);
    std::vector<double> d2(k);
    bool has_prev = false;
    Vec3 prev = Vec3::Zero();
    double r_prev = 0.0;
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      block.gather(runs, v, cell_m);
      const Vec3 lo = runs.coord[v].cast<double>() * cell_m;
      for (std::uint32_t j = runs.start[v]; j < runs.start[v + 1]; ++j) {
        const Vec3& q = runs.points[j];
        std::size_t n = 0;
        if (block.points.size() >= k) {
          // By the triangle inequality q's k-th distance is within r_prev ± |q − prev| (prev: the
          // point answered before, r_prev its k-th distance): the bracket the bisection tries first.
          const double dq = has_prev ? std::sqrt(sq_dist(q, prev)) : 0.0;
          const double g_hi = has_prev ? (r_prev + dq) * (r_prev + dq) * (1.0 + 1e-6) : 0.0;
          const double g_lo = has_prev ? std::pow(std::max(0.0, r_prev - dq), 2) : 0.0;
          select_k(block, j - runs.start[v], q, k, g_lo, g_hi, sel, idx.data(), d2.data());
          n = k;
        }
        // Every point outside the block is at least this far from q.
        const Vec3 f = q - lo;
        const double face = std::min({f.x(), f.y(), f.z(), cell_m - f.x(), cell_m - f.y(), cell_m - f.z()});
        const double gap = cell_m + face - kFaceSlack_m;
        if (!(n == k && gap > 0.0 && d2[k - 1] < gap * gap)) {
          // k points of the block lie within its k-th distance, so the tree's answer does too: a
          // radius just above it (the margin covers the rounding of √ and its square) prunes from
          // the first leaf on.
          const double radius = n == k ? std::sqrt(d2[k - 1]) * (1.0 + 1e-9) + 1e-12 : std::numeric_limits<double>::infinity();
          n = tree.knn(q, k, idx.data(), d2.data(), radius);
        }
        visit(runs.ids[j], idx.data(), n);
        has_prev = n == k;
        prev = q;
        r_prev = n == k ? std::sqrt(d2[k - 1]) : 0.0;
      }
    }
  });
}

}  // namespace raydar
