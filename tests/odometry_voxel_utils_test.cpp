// The shared voxel grid (sim/voxel_utils.hpp) and the one radius convention of the
// neighbour searches.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "odometry/kdtree.hpp"
#include "odometry/local_map.hpp"
#include "sim/rng.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {
namespace {

TEST(VoxelUtils, ForEachVoxelVisitsEachOccupiedVoxelOnceInKeyOrderWithIndicesAscending) {
  // Voxel side 1 m: (0.2, 0.2, 0.2) and (0.9, 0.1, 0.5) share voxel (0, 0, 0); (−0.5, 0, 0) is in
  // (−1, 0, 0); (3.1, 0, 0) in (3, 0, 0).
  const std::vector<Vec3> pts{Vec3(3.1, 0, 0), Vec3(0.2, 0.2, 0.2), Vec3(-0.5, 0, 0), Vec3(0.9, 0.1, 0.5)};
  std::vector<std::vector<std::uint32_t>> runs;
  std::vector<std::uint64_t> keys;
  for_each_voxel(pts, 1.0, [&](std::span<const KeyedPoint> voxel) {
    keys.push_back(voxel.front().first);
    runs.emplace_back();
    for (const KeyedPoint& k : voxel) {
      EXPECT_EQ(k.first, voxel.front().first);
      runs.back().push_back(k.second);
    }
  });
  ASSERT_EQ(runs.size(), 3u);
  for (std::size_t i = 1; i < keys.size(); ++i) EXPECT_LT(keys[i - 1], keys[i]);
  EXPECT_EQ(keys[0], voxel_key(VoxelCoord(-1, 0, 0)));
  EXPECT_EQ(runs[0], (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(keys[1], voxel_key(VoxelCoord(0, 0, 0)));
  EXPECT_EQ(runs[1], (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(keys[2], voxel_key(voxel_of(pts[0], 1.0)));
  EXPECT_EQ(runs[2], (std::vector<std::uint32_t>{0}));
}

TEST(VoxelUtils, RadixSortByKeyGivesStdSortsOrderOfKeyAndIndex) {
  // Clustered keys with many repeats (every byte of the key varies somewhere, the top ones rarely),
  // made in ascending index as for_each_voxel makes them.
  Rng rng = Rng::stream(5, "voxel_sort");
  for (std::size_t n : {0u, 1u, 2u, 300u, 20000u}) {
    std::vector<KeyedPoint> keyed(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 p(rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-5, 5));
      keyed[i] = {voxel_key(voxel_of(i % 97 == 0 ? Vec3(1e4 * p) : p, 4.0)), static_cast<std::uint32_t>(i)};
    }
    std::vector<KeyedPoint> want = keyed;
    std::sort(want.begin(), want.end());
    sort_by_voxel_key(keyed);
    EXPECT_EQ(keyed, want) << n;
  }
}

TEST(VoxelUtils, NegativeCoordinatesFloorAndPackDistinctly) {
  EXPECT_EQ(voxel_of(Vec3(-0.01, 0.0, 0.99), 10.0), VoxelCoord(-1, 0, 9));
  EXPECT_NE(voxel_key(VoxelCoord(-1, 0, 0)), voxel_key(VoxelCoord(1, 0, 0)));
  EXPECT_NE(voxel_key(VoxelCoord(0, -1, 0)), voxel_key(VoxelCoord(0, 0, -1)));
}

TEST(NeighbourSearch, KdTreeAndLocalMapTakeTheSamePlainRadius) {
  // A plane z = 0 on a 0.1 m grid; the query 0.5 m above it.
  std::vector<Vec3> plane;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) plane.emplace_back(0.1 * i, 0.1 * j, 0.0);
  const KdTree tree(plane);
  LocalMapConfig cfg;
  cfg.min_dist_new_point_m = 0.05;
  LocalMap map(cfg);
  ASSERT_EQ(map.insert(plane), plane.size());
  const Vec3 q(1.0, 1.0, 0.5);
  std::size_t idx;
  double d2_tree, d2_map;
  Vec3 m, n;
  EXPECT_FALSE(tree.nearest(q, 0.49, &idx, &d2_tree));
  EXPECT_FALSE(map.nearest(q, 0.49, &m, &n, &d2_map));
  ASSERT_TRUE(tree.nearest(q, 0.51, &idx, &d2_tree));
  ASSERT_TRUE(map.nearest(q, 0.51, &m, &n, &d2_map));
  EXPECT_DOUBLE_EQ(d2_tree, d2_map);
  EXPECT_NEAR(d2_tree, 0.25, 1e-12);
}

}  // namespace
}  // namespace raydar
