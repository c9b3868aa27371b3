// Nearest-neighbour search within a fixed radius over a voxel hash (as in KISS-ICP's
// VoxelHashMap): voxels of the search radius, so the nearest neighbour within it lies in the
// 27 voxels around the query. Built once per target, O(1) queries, no tree.
// A map that will answer many queries per point (ICP: every iteration asks again) also gives
// each voxel next to a point the list of its occupied neighbours, so that a query costs one hash
// lookup, not up to 27 (a query with no point within the radius — half of them on a partial
// overlap — ends there). Measured on the fine grids of a pair (8k target points, radius 12 mm):
// per query 240 -> 90 ns (daylight greenhouse), 220 -> 118 ns (clean); a 30-iteration ICP
// 74 -> 32 ms; the build 0.4 -> 1.5 ms, so it pays from ~1.5 queries per point (4 asked: an ICP
// expects its most iterations, and often stops at half).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "capture/flat_hash_index.hpp"
#include "capture/voxel_cells.hpp"

namespace plantrec {

class VoxelHashMap {
 public:
  // Indexes `points` (copied, in voxel order: a cell's points lie side by side in memory) for
  // radius `max_distance`; with `expected_queries` at least kQueriesPerPointForNeighbours per
  // point, also each voxel's neighbours. The answers are the same either way.
  VoxelHashMap(const std::vector<Eigen::Vector3f>& points, double max_distance, size_t expected_queries = 0);
  // The same with a label per point (its view, say), for the nearest among some labels only.
  VoxelHashMap(const std::vector<Eigen::Vector3f>& points, const std::vector<uint32_t>& label, double max_distance,
               size_t expected_queries = 0);
  static constexpr size_t kQueriesPerPointForNeighbours = 4;
  // Index of the nearest point within max_distance of q, or -1; squared distance in `d2`.
  int nearest(const Eigen::Vector3f& q, float* d2 = nullptr) const;
  // The same among the points whose label is allowed[label] (a map built with labels): the
  // answer a map of those points alone gives (ties too: the lower index wins).
  int nearest(const Eigen::Vector3f& q, const std::vector<uint8_t>& allowed, float* d2 = nullptr) const;
  // Whether any point lies within max_distance of q (stops at the first one found).
  bool hasNeighbour(const Eigen::Vector3f& q) const;

 private:
  static uint64_t key(int x, int y, int z) { return packVoxelKey(x, y, z); }
  // An occupied voxel next to a query's voxel: its cell and its offset from the query's voxel.
  struct Neighbour {
    uint32_t cell;
    int8_t dx, dy, dz;
  };
  void indexNeighbours();
  // Calls visit(cell) for the occupied voxels around voxel (x, y, z), its own first, unless
  // skip(dx, dy, dz) says that box cannot matter.
  template <typename Skip, typename Visit>
  void forEachNeighbour(int x, int y, int z, const Skip& skip, const Visit& visit) const;
  template <typename Skip>
  int nearestAccepted(const Eigen::Vector3f& q, const Skip& skip_from, float* d2) const;

  double max_distance_;
  VoxelCells cells_;  // voxels of the search radius
  std::vector<uint32_t> sorted_label_;  // labels in cells_.sorted's order: a cell's points by label, run by run
  std::vector<uint32_t> run_end_;       // per sorted point, the first point past its label's run in its cell
  // With the neighbour index: voxel -> region r, whose occupied neighbours are
  // neighbours_[near_begin_[r], near_begin_[r + 1]).
  FlatHashIndex regions_;
  std::vector<uint32_t> near_begin_;
  std::vector<Neighbour> neighbours_;
};

}  // namespace plantrec
