#include "odometry/preprocess.hpp"

#include "odometry/point_cloud.hpp"
#include "odometry/scan_products.hpp"

#include "sim/voxel_hash_index.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {

std::vector<Vec3> crop_range(const std::vector<Vec3>& points, double min_range_m, double max_range_m) {
  std::vector<Vec3> out;
  out.reserve(points.size());
  const double lo2 = min_range_m * min_range_m, hi2 = max_range_m * max_range_m;
  for (const Vec3& p : points) {
    const double r2 = p.squaredNorm();
    if (r2 >= lo2 && r2 <= hi2 && p.allFinite()) out.push_back(p);
  }
  return out;
}

std::vector<Vec3> voxel_downsample(const std::vector<Vec3>& points, double voxel_m) {
  if (voxel_m <= 0.0 || points.empty()) return points;
  std::vector<Vec3> out;
  out.reserve(points.size());
  for_each_voxel(points, 1.0 / voxel_m, [&](std::span<const KeyedPoint> voxel) {
    Vec3 sum = Vec3::Zero();
    for (const KeyedPoint& k : voxel) sum += points[k.second];
    out.push_back(sum / static_cast<double>(voxel.size()));
  });
  return out;
}

std::vector<Vec3> remove_radius_outliers(const std::vector<Vec3>& points, double radius_m, int min_neighbors) {
  if (radius_m <= 0.0 || min_neighbors <= 0 || points.empty()) return points;
  // Voxels of side radius_m: every neighbour within radius_m of a point lies in the 27 voxels
  // around its own, so a count over them is exact (each voxel's points are one run of the sorted keys).
  const double inv = 1.0 / radius_m;
  std::vector<KeyedPoint> sorted;
  sorted.reserve(points.size());
  VoxelHashIndex first;  // voxel key → its run's start in `sorted`
  for_each_voxel(points, inv, [&](std::span<const KeyedPoint> voxel) {
    first.insert(voxel.front().first, static_cast<std::uint32_t>(sorted.size()));
    sorted.insert(sorted.end(), voxel.begin(), voxel.end());
  });
  const double r2 = radius_m * radius_m;
  const auto has_neighbors = [&](std::size_t i) {
    const VoxelCoord c = voxel_of(points[i], inv);
    int n = 0;
    // The point's own voxel first: it usually holds a neighbour, and the count stops as soon as it
    // reaches min_neighbors.
    return for_each_voxel_around(c, [&](const VoxelCoord& u) {
      const std::uint64_t key = voxel_key(u);
      std::uint32_t j = first.find(key);
      if (j == VoxelHashIndex::kNone) return false;
      for (; j < sorted.size() && sorted[j].first == key; ++j)
        if (sorted[j].second != i && (points[sorted[j].second] - points[i]).squaredNorm() <= r2 && ++n >= min_neighbors) return true;
      return false;
    });
  };
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (has_neighbors(i)) out.push_back(points[i]);
  return out;
}

std::vector<Vec3> preprocess(const std::vector<Vec3>& points, const PreprocessConfig& cfg) {
  std::vector<Vec3> out = crop_range(points, cfg.min_range_m, cfg.max_range_m);
  if (cfg.voxel_m > 0.0) out = voxel_downsample(out, cfg.voxel_m);
  if (cfg.outlier_radius_m > 0.0) out = remove_radius_outliers(out, cfg.outlier_radius_m, cfg.outlier_min_neighbors);
  return out;
}

std::shared_ptr<const std::vector<Vec3>> preprocessed_scan(const RadarScan& scan, const PreprocessConfig& cfg,
                                                           ScanProducts* products) {
  return shared_product<std::vector<Vec3>>(products, scan, cfg, [&] { return preprocess(radar_points_R(scan), cfg); });
}

}  // namespace raydar
