#pragma once
// A flat open-addressing hash table from packed voxel keys (sim/voxel_utils.hpp) to dense
// indices: the lookup structure of the voxel maps (LocalMap, GaussianVoxelMap, scan_realism's grid), KISS-ICP's
// VoxelHashMap idea with the voxels' data kept in the caller's contiguous array. A lookup is one
// hash and a linear probe over {key, index} slots that sit side by side in memory, where
// std::unordered_map chases a bucket and then a node per lookup; neighbour searches make tens of
// lookups per query, most of them of empty voxels, so this is their cost. Which slot a key lands in
// never reaches a result: callers visit voxels in coordinate order.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sim/voxel_utils.hpp"

namespace raydar {

class VoxelHashIndex {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffu;

  std::size_t size() const { return size_; }
  // The index stored for key, or kNone.
  std::uint32_t find(std::uint64_t key) const {
    if (size_ == 0) return kNone;
    for (std::size_t s = VoxelKeyHash{}(key) & mask_;; s = (s + 1) & mask_) {
      if (slots_[s].key == key) return slots_[s].index;
      if (slots_[s].key == kEmpty) return kNone;
    }
  }
  // Stores key → index; key must not be present yet.
  void insert(std::uint64_t key, std::uint32_t index);
  // Removes every key (keeps the capacity).
  void clear();

 private:
  // voxel_key packs 3 × 21 bits, so the top bit is never set in a key.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  struct Slot {
    std::uint64_t key = kEmpty;
    std::uint32_t index = kNone;
  };
  void grow();

  std::vector<Slot> slots_;  // a power of two in size, at most half full
  std::size_t mask_ = 0, size_ = 0;
};

}  // namespace raydar
