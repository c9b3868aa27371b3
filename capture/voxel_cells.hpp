// Points sorted by the voxel they fall in: each occupied voxel (a cell) holds its points side by
// side in memory and is found by one hash lookup. The store under register/'s VoxelHashMap
// (nearest neighbour within a radius) and capture/'s NeighbourGrid (k nearest).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "capture/flat_hash_index.hpp"

namespace plantrec {

struct VoxelCells {
  // Voxels of size 1 / inverse_size: point p lies in floor(p · inverse_size). Non-finite points
  // are left out.
  VoxelCells(const std::vector<Eigen::Vector3f>& points, float inverse_size);
  Eigen::Vector3i voxelOf(const Eigen::Vector3f& p) const {
    return {int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv))};
  }
  // The cell of voxel v, or FlatHashIndex::kNone.
  uint32_t find(const Eigen::Vector3i& v) const { return index.find(packVoxelKey(v.x(), v.y(), v.z())); }
  size_t size() const { return voxels.size(); }

  float inv;
  FlatHashIndex index;                  // voxel key -> cell
  std::vector<Eigen::Vector3i> voxels;  // per cell, its voxel
  std::vector<uint32_t> begin;          // cell c holds sorted[begin[c], begin[c + 1])
  std::vector<Eigen::Vector3f> sorted;
  std::vector<uint32_t> order;          // per sorted point, its index in the input
};

}  // namespace plantrec
