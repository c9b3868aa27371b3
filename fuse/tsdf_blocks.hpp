// The storage of a TsdfVolume, shared by its integration (tsdf_volume.cpp) and its meshing
// (tsdf_mesh.cpp): voxels in blocks of 4³, the blocks in huge-page chunks, a hash from block
// coordinates to blocks. Internal to fuse/.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include <sys/mman.h>

#include "capture/flat_hash_index.hpp"
#include "fuse/tsdf_volume.hpp"

namespace plantrec::detail {

constexpr int kB = 4;  // voxels per block side
constexpr int kVoxels = kB * kB * kB;
// Voxel i of a block (x fastest) as its offset in the block.
inline Eigen::Vector3i voxelInBlock(int i) { return {i % kB, (i / kB) % kB, i / (kB * kB)}; }

// All bytes zero = never seen (a TSDF value without weight is never read): blocks are zeroed
// memory, allocated in chunks, instead of being constructed one by one.
struct Voxel {
  float tsdf[2];
  float weight[2];
  float color_weight;
  uint16_t rgb[3];       // colour average, 8.8 fixed point
  int8_t reference[3];   // first view direction (voxel -> camera), × 127; 0: not seen yet
  uint8_t views[2];      // frames that saw the surface within the truncation, per side
};
struct Block {
  Voxel v[kVoxels];
};
static_assert(std::is_trivial_v<Block>, "blocks are allocated as zeroed memory");

// Blocks in 2 MB chunks that never move, mapped from the system as zero pages and advised as
// transparent huge pages: a chunk faults in once, not 512 times. Page faults taken by the
// integration's threads at once are what cost here (bench tsdf, 12 box-cut frames into one volume:
// calloc'd 512 KB chunks 33 ms per frame, 4 KB-page mappings 44 ms, huge pages 12 ms).
class BlockPool {
 public:
  size_t size() const { return size_; }
  Block& operator[](size_t i) { return chunks_[i / kChunk].get()[i % kChunk]; }
  const Block& operator[](size_t i) const { return chunks_[i / kChunk].get()[i % kChunk]; }
  void add() {
    if (size_ % kChunk == 0) chunks_.emplace_back(mapChunk());
    ++size_;
  }

 private:
  static constexpr size_t kBytes = size_t(2) << 20;
  static constexpr size_t kChunk = kBytes / sizeof(Block);
  struct Unmap {
    void operator()(Block* b) const { munmap(b, kBytes); }
  };
  // kBytes aligned to kBytes (a huge page needs it): map twice that, give back the ends.
  static Block* mapChunk() {
    void* m = mmap(nullptr, 2 * kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (m == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = reinterpret_cast<uintptr_t>(m), aligned = (start + kBytes - 1) & ~(kBytes - 1);
    if (aligned > start) munmap(m, aligned - start);
    munmap(reinterpret_cast<void*>(aligned + kBytes), start + kBytes - aligned);
    madvise(reinterpret_cast<void*>(aligned), kBytes, MADV_HUGEPAGE);  // a hint: 4 KB pages without THP
    return reinterpret_cast<Block*>(aligned);
  }
  std::vector<std::unique_ptr<Block, Unmap>> chunks_;
  size_t size_ = 0;
};

inline uint64_t blockKey(int x, int y, int z) { return packVoxelKey(x, y, z); }
// floor() without a libm call (baseline x86-64 has no roundss).
inline int floorToInt(float x) {
  const int i = int(x);
  return i - (float(i) > x);
}
inline int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace plantrec::detail

namespace plantrec {

struct TsdfVolume::Impl {
  using Voxel = detail::Voxel;
  TsdfOptions o;
  FlatHashIndex index;                 // block key -> position in storage
  detail::BlockPool storage;           // blocks in allocation order
  std::vector<Eigen::Vector3i> order;  // block coordinates in allocation order (deterministic iteration)
  std::vector<uint32_t> stamp;         // per block: the last frame that touched it
  uint32_t frames = 0;

  const Voxel* voxel(const Eigen::Vector3i& g) const {
    using namespace detail;
    const Eigen::Vector3i b(floorDiv(g.x(), kB), floorDiv(g.y(), kB), floorDiv(g.z(), kB));
    const uint32_t i = index.find(blockKey(b.x(), b.y(), b.z()));
    if (i == FlatHashIndex::kNone) return nullptr;
    const Eigen::Vector3i l = g - kB * b;
    return &storage[i].v[size_t((l.z() * kB + l.y()) * kB + l.x())];
  }
};

}  // namespace plantrec
