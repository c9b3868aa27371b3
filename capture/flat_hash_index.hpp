// An open-addressing hash map from a 63-bit voxel key to a 32-bit index: linear probing in a
// power-of-two table kept at most half full. Voxel lookups are the inner loop of TSDF
// integration (fuse/) and of nearest-neighbour search in ICP (register/); std::unordered_map's
// node chains made them the larger part of both (bench `tsdf`: integration 14.6 -> 11.5 ms per frame).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace plantrec {

// Integer voxel coordinates packed into a key: 21 bits each, two's complement wrapped, unique
// within a million voxels per axis (never the table's empty marker).
inline uint64_t packVoxelKey(int x, int y, int z) {
  return (uint64_t(uint32_t(x) & 0x1fffff) << 42) | (uint64_t(uint32_t(y) & 0x1fffff) << 21) | uint64_t(uint32_t(z) & 0x1fffff);
}

class FlatHashIndex {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  // The value stored for `key`, or kNone.
  uint32_t find(uint64_t key) const {
    if (slots_.empty()) return kNone;
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (slots_[i].first == key) return slots_[i].second;
      if (slots_[i].first == kEmpty) return kNone;
    }
  }
  // Inserts key -> value unless the key is there; returns the stored value.
  uint32_t insert(uint64_t key, uint32_t value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    for (size_t i = slot(key);; i = (i + 1) & mask_) {
      if (slots_[i].first == key) return slots_[i].second;
      if (slots_[i].first == kEmpty) {
        slots_[i] = {key, value};
        ++size_;
        return value;
      }
    }
  }
  size_t size() const { return size_; }
  void reserve(size_t n) {
    while (2 * n > slots_.size()) grow();
  }

 private:
  static constexpr uint64_t kEmpty = UINT64_MAX;  // voxel keys use 63 bits: never a key
  size_t slot(uint64_t key) const { return size_t((key * 0x9E3779B97F4A7C15ull) >> 20) & mask_; }
  void grow() {
    std::vector<std::pair<uint64_t, uint32_t>> old = std::move(slots_);
    slots_.assign(old.empty() ? 1024 : 2 * old.size(), {kEmpty, kNone});
    mask_ = slots_.size() - 1;
    size_ = 0;
    for (const auto& [k, v] : old)
      if (k != kEmpty) insert(k, v);
  }
  std::vector<std::pair<uint64_t, uint32_t>> slots_;
  size_t mask_ = 0, size_ = 0;
};

}  // namespace plantrec
