// The flat voxel-key index of the voxel maps (sim/voxel_hash_index.hpp) against
// std::unordered_map on the same keys.
#include <gtest/gtest.h>

#include <unordered_map>

#include "sim/rng.hpp"
#include "sim/voxel_hash_index.hpp"
#include "sim/voxel_utils.hpp"

namespace raydar {
namespace {

// Keys of voxels around the origin, negative coordinates included, clustered as a map's are.
std::vector<std::uint64_t> random_keys(std::size_t n, Rng& rng) {
  std::vector<std::uint64_t> keys;
  for (std::size_t i = 0; i < n; ++i)
    keys.push_back(voxel_key(voxel_of(Vec3(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-4, 4)), 2.0)));
  return keys;
}

TEST(VoxelHashIndex, FindsWhatAnUnorderedMapFindsThroughGrowthAndClear) {
  Rng rng = Rng::stream(7, "voxel_hash_index");
  VoxelHashIndex index;
  std::unordered_map<std::uint64_t, std::uint32_t> truth;
  EXPECT_EQ(index.find(voxel_key(VoxelCoord(0, 0, 0))), VoxelHashIndex::kNone);  // empty
  for (int round = 0; round < 2; ++round) {
    // 20 000 draws in 120 × 120 × 16 voxels: many repeats, and the table grows several times.
    for (std::uint64_t k : random_keys(20000, rng)) {
      if (truth.count(k)) continue;
      const auto v = static_cast<std::uint32_t>(truth.size());
      truth.emplace(k, v);
      index.insert(k, v);
    }
    ASSERT_EQ(index.size(), truth.size());
    for (const auto& [k, v] : truth) ASSERT_EQ(index.find(k), v);
    // Keys of the same region that were never inserted, and far-away ones.
    for (std::uint64_t k : random_keys(5000, rng)) {
      const auto it = truth.find(k);
      ASSERT_EQ(index.find(k), it == truth.end() ? VoxelHashIndex::kNone : it->second);
    }
    EXPECT_EQ(index.find(voxel_key(VoxelCoord(100000, -100000, 5))), VoxelHashIndex::kNone);
    index.clear();
    EXPECT_EQ(index.size(), 0u);
    for (const auto& kv : truth) ASSERT_EQ(index.find(kv.first), VoxelHashIndex::kNone);
    truth.clear();
  }
}

}  // namespace
}  // namespace raydar
