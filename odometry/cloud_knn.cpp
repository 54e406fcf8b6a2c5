#include "odometry/cloud_knn.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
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

// The k smallest of pick[0..np) (np ≥ k) in canonical order, into idx/d2. Sorting all np would
// cost a mispredicted branch per comparison; instead a threshold t with k ≤ #{d ≤ t} ≤ k + 8 is
// found by bisection with branch-free counts, only those are kept, and they are insertion-sorted.
void select_k(std::vector<std::pair<double, std::size_t>>& pick, std::size_t np, std::size_t k, std::size_t* idx, double* d2) {
  const auto count_le = [&](double t) {
    std::size_t c = 0;
    for (std::size_t m = 0; m < np; ++m) c += pick[m].first <= t;
    return c;
  };
  double lo = 0.0, hi = 0.0;
  for (std::size_t m = 0; m < np; ++m) hi = std::max(hi, pick[m].first);
  std::size_t c_hi = np;
  for (int it = 0; it < 8 && c_hi > k + 8; ++it) {
    const double mid = 0.5 * (lo + hi);
    const std::size_t c = count_le(mid);
    if (c >= k) {
      hi = mid;
      c_hi = c;
    } else {
      lo = mid;
    }
  }
  std::size_t n = 0;
  for (std::size_t m = 0; m < np; ++m) {
    pick[n] = pick[m];
    n += pick[m].first <= hi;
  }
  for (std::size_t i = 1; i < n; ++i) {
    const auto x = pick[i];
    std::size_t j = i;
    for (; j > 0 && x < pick[j - 1]; --j) pick[j] = pick[j - 1];
    pick[j] = x;
  }
  for (std::size_t m = 0; m < k; ++m) {
    d2[m] = pick[m].first;
    idx[m] = pick[m].second;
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
    std::vector<Vec3> cand;
    std::vector<std::size_t> cand_id;
    std::vector<std::size_t> idx(k);
    std::vector<double> d2(k);
    bool has_prev = false;
    Vec3 prev = Vec3::Zero();
    double r_prev = 0.0;
    std::vector<std::pair<double, std::size_t>> pick;
    for (std::size_t v = r.begin(); v != r.end(); ++v) {
      // Candidates: the voxel's own points, then the 26 voxels around it (the order does not reach
      // the answer: the selection orders by distance and index).
      cand.clear();
      cand_id.clear();
      const auto gather = [&](std::uint32_t u) {
        cand.insert(cand.end(), runs.points.begin() + runs.start[u], runs.points.begin() + runs.start[u + 1]);
        cand_id.insert(cand_id.end(), runs.ids.begin() + runs.start[u], runs.ids.begin() + runs.start[u + 1]);
      };
      gather(static_cast<std::uint32_t>(v));
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            if (dx == 0 && dy == 0 && dz == 0) continue;
            const std::uint32_t u = runs.index.find(voxel_key(runs.coord[v] + VoxelCoord(dx, dy, dz)));
            if (u != VoxelHashIndex::kNone) gather(u);
          }
      const Vec3 lo = runs.coord[v].cast<double>() * cell_m;
      for (std::uint32_t j = runs.start[v]; j < runs.start[v + 1]; ++j) {
        const Vec3& q = runs.points[j];
        // The k smallest candidates in canonical order. By the triangle inequality q's k-th
        // nearest is within r_prev + |q − prev| (prev: the point answered before, r_prev its k-th
        // distance), so only candidates within that bound are sorted; if fewer than k candidates
        // lie within it, all are. Either way the k smallest are the same.
        const double bound = has_prev ? std::pow(r_prev + std::sqrt(sq_dist(q, prev)), 2) * (1.0 + 1e-6)
                                      : std::numeric_limits<double>::infinity();
        pick.resize(cand.size());
        std::size_t np = 0;
        for (std::size_t m = 0; m < cand.size(); ++m) {
          const double d = sq_dist(q, cand[m]);
          pick[np] = {d, cand_id[m]};
          np += d <= bound;  // branch-free compaction
        }
        if (np < k) {
          np = 0;
          for (std::size_t m = 0; m < cand.size(); ++m) pick[np++] = {sq_dist(q, cand[m]), cand_id[m]};
        }
        std::size_t n = 0;
        if (np >= k) {
          n = k;
          select_k(pick, np, k, idx.data(), d2.data());
        }
        // Every point outside the block is at least this far from q.
        const Vec3 f = q - lo;
        const double face = std::min({f.x(), f.y(), f.z(), cell_m - f.x(), cell_m - f.y(), cell_m - f.z()});
        const double gap = cell_m + face - kFaceSlack_m;
        if (!(n == k && gap > 0.0 && d2[k - 1] < gap * gap)) n = tree.knn(q, k, idx.data(), d2.data());
        visit(runs.ids[j], idx.data(), n);
        has_prev = n == k;
        prev = q;
        r_prev = n == k ? std::sqrt(d2[k - 1]) : 0.0;
      }
    }
  });
}

}  // namespace raydar
