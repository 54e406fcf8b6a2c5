#include "odometry/local_map.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "odometry/covariance.hpp"

namespace raydar {

LocalMap::LocalMap(const LocalMapConfig& cfg) : cfg_(cfg), inv_cell_(1.0 / cfg.cell_m) {}

// Visits cells in Chebyshev rings r = 0, 1, … around q's cell. After ring r every point closer
// than r·cell + (distance from q to its own cell's faces) has been seen; `visit(cell)` returns
// the squared distance that still needs covering (its current worst accepted distance), and the
// walk stops once that is covered or the rings pass radius_m (or at once when visit returns a
// negative value: the caller has its answer). A cell whose box lies farther from q
// than that distance cannot improve the answer and is skipped before its hash lookup, and a found
// cell whose points' box lies farther is skipped before its points are read (exact: the answer is
// the same as visiting it), so a query near its nearest point probes a few cells, not 27.
template <class Visit>
void LocalMap::visit_rings(const Vec3& q, double radius_m, Visit&& visit) const {
  const VoxelCoord c = voxel_of(q, inv_cell_);
  const Vec3 lo = c.cast<double>() * cfg_.cell_m;
  const Vec3 f = q - lo;
  const double face = std::min({f.x(), f.y(), f.z(), cfg_.cell_m - f.x(), cfg_.cell_m - f.y(), cfg_.cell_m - f.z()});
  const int rings = static_cast<int>(std::ceil(radius_m * inv_cell_));
  // Gap from q to the slab of cells at offset d along one axis (0 for its own slab).
  const auto gap = [&](int d, double f_axis) {
    if (d == 0) return 0.0;
    return d > 0 ? (d - 1) * cfg_.cell_m + (cfg_.cell_m - f_axis) : (-d - 1) * cfg_.cell_m + f_axis;
  };
  // Rounding slack: a point on a cell face must never be skipped.
  constexpr double kSlack = 1e-12;
  double need2 = radius_m * radius_m;
  for (int r = 0; r <= rings; ++r) {
    for (int dx = -r; dx <= r; ++dx) {
      const double gx = gap(dx, f.x()), gx2 = gx * gx;
      if (gx2 > need2 + kSlack) continue;
      for (int dy = -r; dy <= r; ++dy) {
        const double gy = gap(dy, f.y()), gxy2 = gx2 + gy * gy;
        if (gxy2 > need2 + kSlack) continue;
        const bool on_shell = std::abs(dx) == r || std::abs(dy) == r;
        // Inside the ring's x–y square only its two z faces belong to ring r.
        for (int dz = -r; dz <= r; dz += (on_shell || r == 0) ? 1 : 2 * r) {
          const double gz = gap(dz, f.z());
          if (gxy2 + gz * gz > need2 + kSlack) continue;
          const std::uint32_t i = index_.find(voxel_key(c + VoxelCoord(dx, dy, dz)));
          if (i == VoxelHashIndex::kNone) continue;
          const Cell& cell = cells_[i];
          double b2 = 0.0;  // squared gap from q to the box of the cell's points
          for (int a = 0; a < 3; ++a) {
            const double g = std::max({0.0, static_cast<double>(cell.lo[a]) - q[a], q[a] - static_cast<double>(cell.hi[a])});
            b2 += g * g;
          }
          if (b2 > need2 + kSlack) continue;
          need2 = visit(cell);
          if (need2 < 0.0) return;
        }
      }
    }
    const double covered = r * cfg_.cell_m + face;
    if (need2 <= covered * covered) return;
  }
}

std::size_t LocalMap::knn(const Vec3& q, std::size_t k, double radius_m, Vec3* points, double* sq_dists) const {
  std::size_t n = 0;
  const double max2 = radius_m * radius_m;
  visit_rings(q, radius_m, [&](const Cell& cell) {
    for (const Vec3& p : cell.points) {
      const double d2 = (p - q).squaredNorm();
      if (d2 >= max2 || (n == k && d2 >= sq_dists[k - 1])) continue;
      std::size_t i = n < k ? n++ : k - 1;  // insertion into the sorted buffer
      while (i > 0 && sq_dists[i - 1] > d2) {
        sq_dists[i] = sq_dists[i - 1];
        points[i] = points[i - 1];
        --i;
      }
      sq_dists[i] = d2;
      points[i] = p;
    }
    return n == k ? sq_dists[k - 1] : max2;
  });
  return n;
}

// The same cells as knn(q, 1, radius_m) visits while it has found nothing (its need2 stays
// radius_m², so it skips the same cells), left at the first point closer than radius_m: the same
// yes or no.
bool LocalMap::any_within(const Vec3& q, double radius_m) const {
  const double max2 = radius_m * radius_m;
  bool found = false;
  visit_rings(q, radius_m, [&](const Cell& cell) {
    for (const Vec3& p : cell.points)
      if ((p - q).squaredNorm() < max2) {
        found = true;
        return -1.0;
      }
    return max2;
  });
  return found;
}

bool LocalMap::nearest(const Vec3& q, double radius_m, Vec3* point, Vec3* normal, double* sq_dist_m2) const {
  double best = radius_m * radius_m;
  const Cell* best_cell = nullptr;
  std::size_t best_i = 0;
  visit_rings(q, radius_m, [&](const Cell& cell) {
    if (cell.no_normal == 0) {  // every point is a candidate: the test below without its loads
      for (std::size_t i = 0; i < cell.points.size(); ++i) {
        const double d2 = (cell.points[i] - q).squaredNorm();
        if (d2 < best) {
          best = d2;
          best_cell = &cell;
          best_i = i;
        }
      }
      return best;
    }
    for (std::size_t i = 0; i < cell.points.size(); ++i) {
      const double d2 = (cell.points[i] - q).squaredNorm();
      if (d2 < best && cell.normals[i].squaredNorm() > 0.0) {
        best = d2;
        best_cell = &cell;
        best_i = i;
      }
    }
    return best;
  });
  if (!best_cell) return false;
  *point = best_cell->points[best_i];
  *normal = best_cell->normals[best_i];
  *sq_dist_m2 = best;
  return true;
}

std::size_t LocalMap::insert(const std::vector<Vec3>& points_W) {
  // 1. The density test against the map as it was (norlab: scan points are not tested against
  //    each other, only against the existing map).
  std::vector<char> accept(points_W.size(), 1);
  if (n_points_ > 0) {
    const double min_d = cfg_.min_dist_new_point_m;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points_W.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) accept[i] = !any_within(points_W[i], min_d);
    });
  }
  // 2. Insert, remembering where each new point went (cell, position in it).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> added;
  for (std::size_t i = 0; i < points_W.size(); ++i) {
    if (!accept[i]) continue;
    const std::uint64_t key = voxel_key(voxel_of(points_W[i], inv_cell_));
    std::uint32_t c = index_.find(key);
    if (c == VoxelHashIndex::kNone) {
      c = static_cast<std::uint32_t>(cells_.size());
      cells_.emplace_back();
      keys_.push_back(key);
      firsts_.push_back(points_W[i]);
      index_.insert(key, c);
    }
    Cell& cell = cells_[c];
    for (int a = 0; a < 3; ++a) {
      const double v = points_W[i][a];
      float down = static_cast<float>(v), up = down;
      if (static_cast<double>(down) > v) down = std::nextafter(down, -std::numeric_limits<float>::infinity());
      if (static_cast<double>(up) < v) up = std::nextafter(up, std::numeric_limits<float>::infinity());
      cell.lo[a] = cell.points.empty() ? down : std::min(cell.lo[a], down);
      cell.hi[a] = cell.points.empty() ? up : std::max(cell.hi[a], up);
    }
    cell.points.push_back(points_W[i]);
    cell.normals.push_back(Vec3::Zero());
    added.emplace_back(c, static_cast<std::uint32_t>(cell.points.size() - 1));
  }
  n_points_ += added.size();
  // 3. Normals of the new points from their k nearest map neighbours (map is read-only here; each
  //    task writes only its own points' normals).
  const std::size_t k = static_cast<std::size_t>(std::max(cfg_.normal_knn, 3));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, added.size(), 128), [&](const tbb::blocked_range<std::size_t>& r) {
    std::vector<Vec3> nb(k);
    std::vector<double> d2(k);
    std::vector<std::size_t> idx(k);
    for (std::size_t j = 0; j < k; ++j) idx[j] = j;
    for (std::size_t a = r.begin(); a != r.end(); ++a) {
      Cell& cell = cells_[added[a].first];
      const Vec3 p = cell.points[added[a].second];
      const std::size_t n = knn(p, k, cfg_.normal_max_radius_m, nb.data(), d2.data());
      if (n < 5) continue;  // too few neighbours for a plane: the point is never a match target
      cell.normals[added[a].second] = normal_of(sample_covariance(nb, idx.data(), n, p));
    }
  });
  for (const auto& [c, i] : added) cells_[c].no_normal += cells_[c].normals[i].squaredNorm() > 0.0 ? 0 : 1;
  return added.size();
}

void LocalMap::crop(const Vec3& center_W, double radius_m) {
  const double r2 = (radius_m + cfg_.cell_m) * (radius_m + cfg_.cell_m);
  // Compact the kept cells in place (their order is kept), then index them afresh.
  std::size_t kept = 0;
  // A cell is never empty (it is made for a point), so its first point is its test.
  for (std::size_t i = 0; i < cells_.size(); ++i) {
    if ((firsts_[i] - center_W).squaredNorm() > r2) {
      n_points_ -= cells_[i].points.size();
      continue;
    }
    if (kept != i) {
      cells_[kept] = std::move(cells_[i]);
      keys_[kept] = keys_[i];
      firsts_[kept] = firsts_[i];
    }
    ++kept;
  }
  if (kept == cells_.size()) return;
  cells_.resize(kept);
  keys_.resize(kept);
  firsts_.resize(kept);
  index_.clear();
  for (std::size_t i = 0; i < kept; ++i) index_.insert(keys_[i], static_cast<std::uint32_t>(i));
}

}  // namespace raydar
