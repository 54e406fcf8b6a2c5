#include "sim/voxel_hash_index.hpp"

#include <algorithm>

namespace raydar {

void VoxelHashIndex::insert(std::uint64_t key, std::uint32_t index) {
  if (2 * (size_ + 1) > slots_.size()) grow();
  std::size_t s = VoxelKeyHash{}(key) & mask_;
  while (slots_[s].key != kEmpty) s = (s + 1) & mask_;
  slots_[s] = {key, index};
  ++size_;
}

void VoxelHashIndex::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
  size_ = 0;
}

void VoxelHashIndex::grow() {
  const std::vector<Slot> old = std::move(slots_);
  slots_.assign(std::max<std::size_t>(64, 2 * old.size()), Slot{});
  mask_ = slots_.size() - 1;
  size_ = 0;
  for (const Slot& s : old)
    if (s.key != kEmpty) insert(s.key, s.index);
}

}  // namespace raydar
