#pragma once
// The NDT voxel grid of Biber & Straßer 2003 / Magnusson 2009: one Gaussian per occupied voxel
// (PCL VoxelGridCovariance semantics), over the shared voxel keys of sim/voxel_utils.hpp.
#include <cstdint>
#include <vector>

#include "sim/types.hpp"
#include "sim/voxel_hash_index.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {

struct GaussianVoxel {
  Vec3 mean = Vec3::Zero();
  Mat3 inv_cov = Mat3::Identity();
  int count = 0;
};

struct NdtMapConfig {
  double resolution_m = 1.0;        // voxel side (ndt_omp / 4DRadarSLAM reg_resolution)
  int min_points_per_voxel = 6;     // fewer points: the voxel is not used (PCL default)
  double min_eigenvalue_ratio = 0.01;  // eigenvalues inflated to ≥ this × the largest (PCL default)
};

class GaussianVoxelMap {
 public:
  GaussianVoxelMap() = default;
  GaussianVoxelMap(const std::vector<Vec3>& points, const NdtMapConfig& cfg);

  double resolution() const { return cfg_.resolution_m; }
  std::size_t size() const { return voxels_.size(); }
  const std::vector<GaussianVoxel>& voxels() const { return voxels_; }
  // DIRECT7 neighbourhood: the voxel containing q and its 6 face neighbours, those that exist.
  // Writes up to 7 pointers to `out`, returns how many.
  int direct7(const Vec3& q, const GaussianVoxel** out) const;

 private:
  NdtMapConfig cfg_;
  double inv_res_ = 1.0;
  std::vector<GaussianVoxel> voxels_;
  VoxelHashIndex index_;  // voxel key → position in voxels_
};

}  // namespace raydar
