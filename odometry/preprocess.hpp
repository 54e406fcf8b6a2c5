#pragma once
// Scan preprocessing shared by every scan matcher (KISS-ICP `Preprocessing`/`VoxelUtils` pattern;
// the 4DRadarSLAM preprocessing nodelet's order: range crop → voxel grid → radius outlier removal).
// Free functions over contiguous points; all outputs are deterministic functions of the input.
#include <memory>
#include <vector>

#include "sim/measurements.hpp"
#include "sim/types.hpp"

namespace raydar {

class ScanProducts;  // odometry/scan_products.hpp

struct PreprocessConfig {
  double min_range_m = 0.0;        // keep points with min_range_m ≤ ‖p‖ ≤ max_range_m (sensor frame)
  double max_range_m = 1e9;
  double voxel_m = 0.0;            // voxel-grid centroid downsampling; 0 = off
  double outlier_radius_m = 0.0;   // radius outlier removal; 0 = off
  int outlier_min_neighbors = 1;   // a point needs this many other points within outlier_radius_m

  bool operator==(const PreprocessConfig&) const = default;
};

std::vector<Vec3> crop_range(const std::vector<Vec3>& points, double min_range_m, double max_range_m);

// One point per occupied voxel of side voxel_m: the centroid of the voxel's points (PCL VoxelGrid
// semantics). Output is ordered by voxel key (for_each_voxel, sim/voxel_utils.hpp).
std::vector<Vec3> voxel_downsample(const std::vector<Vec3>& points, double voxel_m);

// Drops points with fewer than min_neighbors other points within radius_m (PCL RadiusOutlierRemoval);
// the survivors keep their order.
std::vector<Vec3> remove_radius_outliers(const std::vector<Vec3>& points, double radius_m, int min_neighbors);

// crop_range → voxel_downsample → remove_radius_outliers, each skipped when switched off.
std::vector<Vec3> preprocess(const std::vector<Vec3>& points, const PreprocessConfig& cfg);

// preprocess() of the scan's radar-frame points, shared through `products` with every method that
// preprocesses this scan with an equal configuration (nullptr: made here).
std::shared_ptr<const std::vector<Vec3>> preprocessed_scan(const RadarScan& scan, const PreprocessConfig& cfg,
                                                           ScanProducts* products);

}  // namespace raydar
