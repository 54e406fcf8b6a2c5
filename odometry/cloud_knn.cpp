#include "odometry/cloud_knn.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sim/float_distances.hpp"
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

// Single-precision pre-filter (exact; sim/float_distances.hpp, tests in odometry_knn_test): if k
// candidates have f ≤ t, the exact k-th distance is ≤ t + slack, so every candidate of the exact
// answer has f ≤ t + 2·slack: only those go on to the exact selection.
// The bisection of t stops when at most k + this many candidates have f ≤ t. [modelling choice:
// speed only, measured on mine scans with raydar_bench; the answer does not depend on it]
constexpr std::size_t kSurplus = 8;

// One voxel's candidates: its own points first, then those of the 26 voxels around it (the order
// does not reach the answer: the selection orders by distance and index).
struct Block {
  std::vector<Vec3> points;
  std::vector<std::size_t> ids;
  FloatOffsets off;      // offsets from the block's centre
  float all_m2 = 0.0f;  // bound on every f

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
    off.assign(points.data(), points.size(), o);
    const double B = off.bound_m, slack_m2 = off.slack_m2;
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
  b.off.squared_distances(b.off.x[jq], b.off.y[jq], b.off.z[jq], s.f);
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
  const float keep = static_cast<float>((static_cast<double>(hi) + 2.0 * b.off.slack_m2) * (1.0 + 1e-6));  // rounded up
  const std::size_t ns = compact_within(s.f, keep, s.survivor);
  // The survivors in exact (distance, index) order: pre-ordered by f (about uniform: the neighbours
  // within r of a surface point grow as r²), then an insertion sort on the exact keys.
  s.pick.resize(ns);
  bucket_order(s.f, s.survivor.data(), ns, keep, s.bucket,
               [&](std::uint32_t pos, std::uint32_t m) { s.pick[pos] = {sq_dist(q, b.points[m]), b.ids[m]}; });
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
