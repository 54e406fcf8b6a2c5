#pragma once
// The monolithic local map of the scan-to-submap ICP (norlab_icp_mapper `Map` semantics): a new
// point enters only if its nearest map point is at least min_dist_new_point_m away; each map point
// carries a normal from its normal_knn nearest map neighbours; the map is kept within the sensor
// range around the vehicle. Storage is a voxel hash of small cells (KISS-ICP VoxelHashMap layout):
// the cells in one array, found through a flat VoxelHashIndex; nearest-neighbour queries search
// rings of cells outward, skipping cells that cannot hold a closer point, until the answer is exact.
//
// Normals are computed once, when a point enters, from the map after the whole scan is inserted
// (norlab recomputes every map normal after each update; that costs O(map) per scan, too slow for
// 80 Hz, and a point's neighbourhood barely changes after the scans that first see it).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/types.hpp"
#include "sim/voxel_hash_index.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {

struct LocalMapConfig {
  double min_dist_new_point_m = 0.1;  // the study's map density (norlab default 0.03)
  int normal_knn = 15;                // the study's "15 NN for normals"
  double normal_max_radius_m = 1.5;   // neighbours beyond this do not enter a normal
  double cell_m = 0.5;                // hash cell side; only speed depends on it
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapConfig& cfg = {});

  std::size_t size() const { return n_points_; }
  bool empty() const { return n_points_ == 0; }

  // Adds the points (world frame) that are at least min_dist_new_point_m from every point already
  // in the map, then estimates their normals. Returns how many were added.
  std::size_t insert(const std::vector<Vec3>& points_W);
  // Drops cells whose centre is farther than radius_m from center_W.
  void crop(const Vec3& center_W, double radius_m);

  // Nearest map point with a valid normal closer than radius_m to q. False if none.
  bool nearest(const Vec3& q, double radius_m, Vec3* point, Vec3* normal, double* sq_dist_m2) const;

 private:
  struct Cell {
    // Bounds of the points, rounded outward to float: a cell whose points all lie farther than the
    // walk's need is skipped without loading them.
    float lo[3] = {0.0f, 0.0f, 0.0f}, hi[3] = {0.0f, 0.0f, 0.0f};
    std::vector<Vec3> points;
    std::vector<Vec3> normals;  // zero when the neighbourhood was too small for a normal
    std::uint32_t no_normal = 0;  // how many of the normals are zero (none: nearest skips the test)
  };
  // Up to k nearest map points closer than radius_m (closest first); returns the count.
  std::size_t knn(const Vec3& q, std::size_t k, double radius_m, Vec3* points, double* sq_dists) const;
  // Whether a map point lies closer than radius_m to q: knn(q, 1, radius_m) > 0, stopping at the first.
  bool any_within(const Vec3& q, double radius_m) const;
  template <class Visit>
  void visit_rings(const Vec3& q, double radius_m, Visit&& visit) const;

  LocalMapConfig cfg_;
  double inv_cell_;
  std::vector<Cell> cells_;
  std::vector<std::uint64_t> keys_;  // keys_[i]: cells_[i]'s voxel key
  std::vector<Vec3> firsts_;         // firsts_[i]: cells_[i]'s first point (the crop's test, in one array)
  VoxelHashIndex index_;             // voxel key → position in cells_
  std::size_t n_points_ = 0;
};

}  // namespace raydar
