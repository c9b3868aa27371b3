// Nearest-neighbour search within a fixed radius over a voxel hash (as in KISS-ICP's
// VoxelHashMap): voxels of the search radius, so the nearest neighbour within it lies in the
// 27 voxels around the query. Built once per target, O(1) queries, no tree.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "capture/flat_hash_index.hpp"

namespace plantrec {

class VoxelHashMap {
 public:
  // Indexes `points` (copied, in voxel order: a cell's points lie side by side in memory) for
  // radius `max_distance`.
  VoxelHashMap(const std::vector<Eigen::Vector3f>& points, double max_distance);
  // Index of the nearest point within max_distance of q, or -1; squared distance in `d2`.
  int nearest(const Eigen::Vector3f& q, float* d2 = nullptr) const;
  // Whether any point lies within max_distance of q (stops at the first one found).
  bool hasNeighbour(const Eigen::Vector3f& q) const;

 private:
  static uint64_t key(int x, int y, int z) { return packVoxelKey(x, y, z); }
  double max_distance_;
  float inv_;
  // Voxel -> cell c, whose points are sorted_[begin_[c], begin_[c + 1]), with their indices in
  // the input at order_[...].
  FlatHashIndex cells_;
  std::vector<uint32_t> begin_, order_;
  std::vector<Eigen::Vector3f> sorted_;
};

}  // namespace plantrec
