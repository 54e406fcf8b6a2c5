#include "sensors/scan_realism.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "sim/float_distances.hpp"
#include "sim/point_moments.hpp"
#include "sim/voxel_hash_index.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {

namespace {

// The previous cloud in a grid of cells of side `radius`: the points within the radius of any point
// lie in the 27 cells around its own. Each cell's points sit side by side (grouped by voxel key,
// sim/voxel_utils.hpp) behind a flat key index (sim/voxel_hash_index.hpp). The queries are taken a
// cell at a time, so the 27 lookups and the gathering of their points into one contiguous block are
// paid once per occupied query cell, not per query; the candidates are the same set whatever the
// layout, and the caller orders them by (distance, index).
class Grid {
 public:
  Grid(const std::vector<Vec3>& pts, double radius) : inv_(1.0 / radius) {
    pts_.reserve(pts.size());
    index_of_.reserve(pts.size());
    for_each_voxel(pts, inv_, [&](std::span<const KeyedPoint> run) {
      cells_.insert(run.front().first, static_cast<std::uint32_t>(begin_.size()));
      begin_.push_back(static_cast<std::uint32_t>(pts_.size()));
      for (const KeyedPoint& k : run) {
        pts_.push_back(pts[k.second]);
        index_of_.push_back(k.second);
      }
    });
    begin_.push_back(static_cast<std::uint32_t>(pts_.size()));
  }
  double inverse_cell() const { return inv_; }
  // The points of the 27 cells around cell c (and their indices into the cloud given), replacing
  // what the buffers held.
  void gather(const VoxelCoord& c, std::vector<Vec3>& pts, std::vector<std::uint32_t>& index) const {
    pts.clear();
    index.clear();
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::uint32_t v = cells_.find(voxel_key(VoxelCoord(c.x() + dx, c.y() + dy, c.z() + dz)));
          if (v == VoxelHashIndex::kNone) continue;
          pts.insert(pts.end(), pts_.begin() + begin_[v], pts_.begin() + begin_[v + 1]);
          index.insert(index.end(), index_of_.begin() + begin_[v], index_of_.begin() + begin_[v + 1]);
        }
  }

 private:
  double inv_;
  VoxelHashIndex cells_;                 // voxel key → cell
  std::vector<std::uint32_t> begin_;     // cell → its first point in pts_ (one past the last cell's end)
  std::vector<Vec3> pts_;                // the points, cell by cell
  std::vector<std::uint32_t> index_of_;  // pts_[j] is the cloud's point index_of_[j]
};

// Distance of q to the least-squares plane of the given points (normal: the smallest eigenvector
// of their covariance).
double point_to_plane(const Vec3& q, const std::vector<Vec3>& pts, const std::vector<std::pair<double, std::uint32_t>>& nb,
                      std::size_t k) {
  Vec3 mean = Vec3::Zero();
  for (std::size_t j = 0; j < k; ++j) mean += pts[nb[j].second];
  mean /= static_cast<double>(k);
  const Mat3 cov = scatter_about(k, mean, [&](std::size_t j) -> const Vec3& { return pts[nb[j].second]; });
  const Eigen::SelfAdjointEigenSolver<Mat3> es(cov);
  return std::abs(es.eigenvectors().col(0).dot(q - mean));
}

}  // namespace

ScanRealism scan_realism(const std::vector<Vec3>& prev_S, const std::vector<Vec3>& curr_S, const Iso3& T_prev_curr,
                         const ScanRealismConfig& cfg) {
  ScanRealism out;
  out.points = curr_S.size();
  if (curr_S.empty()) return out;
  const double radius = std::max(cfg.plane_radius_m, cfg.repeat_radius_m);
  const Grid grid(prev_S, radius);
  std::vector<Vec3> queries;  // the current points in the previous frame
  queries.reserve(curr_S.size());
  for (const Vec3& c : curr_S) queries.push_back(T_prev_curr * c);
  const std::size_t k_max = static_cast<std::size_t>(std::max(cfg.plane_neighbours, 1));
  const double r2 = radius * radius;
  // Per query cell, on whichever thread takes it: its candidates (and their float offsets from the
  // cell's centre), and per query its nearest k_max within the radius in (squared distance,
  // index) order, kept by insertion.
  struct Scratch {
    std::vector<Vec3> cand;
    std::vector<std::uint32_t> cand_index;
    FloatOffsets off;
    std::vector<float> f;
    std::vector<std::uint32_t> survivor, bucket, ordered;
    std::vector<std::pair<double, std::uint32_t>> nb;
  };
  std::vector<std::uint32_t> order;       // the queries cell by cell, the cells in key order
  std::vector<std::uint32_t> cell_begin;  // cell → its first query in order (one past the last's end)
  order.reserve(queries.size());
  for_each_voxel(queries, grid.inverse_cell(), [&](std::span<const KeyedPoint> run) {
    cell_begin.push_back(static_cast<std::uint32_t>(order.size()));
    for (const KeyedPoint& kp : run) order.push_back(kp.second);
  });
  const std::size_t n_cells = cell_begin.size();
  cell_begin.push_back(static_cast<std::uint32_t>(order.size()));
  std::vector<std::size_t> repeated_in(n_cells, 0);
  std::vector<double> dist_of(order.size(), 0.0);  // by position in order, where planar
  std::vector<unsigned char> planar(order.size(), 0);
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_cells, 64), [&](const tbb::blocked_range<std::size_t>& range) {
    Scratch& s = scratch.local();
    for (std::size_t c = range.begin(); c != range.end(); ++c) {
      const VoxelCoord cell = voxel_of(queries[order[cell_begin[c]]], grid.inverse_cell());
      grid.gather(cell, s.cand, s.cand_index);
      if (s.cand.empty()) continue;
      // The float offsets from the cell's centre; their bound covers the queries' offsets too.
      const Vec3 o = (cell.cast<double>() + Vec3::Constant(0.5)) * radius;
      double bound = 0.0;
      for (std::uint32_t i = cell_begin[c]; i < cell_begin[c + 1]; ++i) bound = std::max(bound, (queries[order[i]] - o).cwiseAbs().maxCoeff());
      s.off.assign(s.cand.data(), s.cand.size(), o, bound);
      // Every candidate within the radius has f ≤ r² + slack (rounded up).
      const float keep = static_cast<float>((r2 + s.off.slack_m2) * (1.0 + 1e-6));
      for (std::uint32_t i = cell_begin[c]; i < cell_begin[c + 1]; ++i) {
        const Vec3& q = queries[order[i]];
        const Vec3 dq = q - o;
        s.off.squared_distances(static_cast<float>(dq.x()), static_cast<float>(dq.y()), static_cast<float>(dq.z()), s.f);
        const std::size_t ns = compact_within(s.f, keep, s.survivor);
        // The survivors pre-ordered by f, then the exact selection on them, nearest buckets first.
        s.ordered.resize(ns);
        const auto end = bucket_order(s.f, s.survivor.data(), ns, keep, s.bucket, [&](std::uint32_t pos, std::uint32_t m) { s.ordered[pos] = m; });
        s.nb.clear();
        for (std::uint32_t b = 0, w = 0; b < kFloatBuckets; w = end[b++]) {
          // Every candidate of bucket b and later has d ≥ its lower edge − slack: once that passes
          // the k-th distance held, none of them can enter.
          if (s.nb.size() == k_max && b * static_cast<double>(keep) / kFloatBuckets * (1.0 - 1e-5) - s.off.slack_m2 > s.nb.back().first)
            break;
          for (; w < end[b]; ++w) {
            const std::uint32_t j = s.ordered[w];
            const double d2 = (s.cand[j] - q).squaredNorm();
            if (!(d2 <= r2)) continue;
            const std::pair<double, std::uint32_t> e(d2, s.cand_index[j]);
            if (s.nb.size() == k_max && !(e < s.nb.back())) continue;
            if (s.nb.size() < k_max) s.nb.push_back(e);
            std::size_t t = s.nb.size() - 1;
            for (; t > 0 && e < s.nb[t - 1]; --t) s.nb[t] = s.nb[t - 1];
            s.nb[t] = e;
          }
        }
        if (s.nb.empty()) continue;
        const std::size_t k = s.nb.size();
        if (s.nb[0].first <= cfg.repeat_radius_m * cfg.repeat_radius_m) ++repeated_in[c];
        if (s.nb[k - 1].first > cfg.plane_radius_m * cfg.plane_radius_m) continue;
        if (k < static_cast<std::size_t>(cfg.min_plane_neighbours)) continue;
        dist_of[i] = point_to_plane(q, prev_S, s.nb, k);
        planar[i] = 1;
      }
    }
  });
  std::size_t repeated = 0;
  std::vector<double> dist;  // only their median is reported, so the order is the cells'
  for (const std::size_t r : repeated_in) repeated += r;
  for (std::size_t i = 0; i < order.size(); ++i)
    if (planar[i]) dist.push_back(dist_of[i]);
  out.repeatability = static_cast<double>(repeated) / static_cast<double>(curr_S.size());
  out.with_plane = dist.size();
  if (!dist.empty()) {
    const auto mid = dist.begin() + static_cast<std::ptrdiff_t>(dist.size() / 2);
    std::nth_element(dist.begin(), mid, dist.end());
    out.median_point_to_plane_m = *mid;
  }
  return out;
}

}  // namespace raydar
