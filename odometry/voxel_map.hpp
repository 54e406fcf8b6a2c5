#pragma once
// Voxel hashing shared by the local point map (ICP) and the NDT Gaussian map: integer voxel
// coordinates of a point, and the NDT voxel grid of Biber & Straßer 2003 / Magnusson 2009 (one
// Gaussian per occupied voxel, PCL VoxelGridCovariance semantics).
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "odometry/preprocess.hpp"
#include "sim/types.hpp"

namespace raydar {

using VoxelCoord = Eigen::Matrix<std::int64_t, 3, 1>;

inline VoxelCoord voxel_of(const Vec3& p, double inv_size) {
  return VoxelCoord(static_cast<std::int64_t>(std::floor(p.x() * inv_size)), static_cast<std::int64_t>(std::floor(p.y() * inv_size)),
                    static_cast<std::int64_t>(std::floor(p.z() * inv_size)));
}
inline std::uint64_t voxel_key(const VoxelCoord& c) { return pack_voxel(c.x(), c.y(), c.z()); }

// A hash for packed voxel keys (the packed bits are very regular; mix them before bucketing).
struct VoxelKeyHash {
  std::size_t operator()(std::uint64_t k) const noexcept {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
};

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
  std::unordered_map<std::uint64_t, std::uint32_t, VoxelKeyHash> index_;
};

}  // namespace raydar
