// Exact k nearest neighbours of a cloud's own points on a uniform grid: the points sorted by
// cell, a query searching shells of cells outwards (Chebyshev rings) until no unseen cell can
// hold a nearer point than the k-th found. Written for the statistical outlier test, where
// PCL's kd-tree queries were its whole time (bench speed: 35 ms of a view's 90 ms preprocessing).
// Against PCL's kd-tree, the same queries on one thread: a clean view (14k points, k = 50)
// 74 -> 52 ms, a daylight-greenhouse view (speckle) 79 -> 77 ms, a fused cloud (164k points,
// k = 20) 726 -> 406 ms.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "capture/voxel_cells.hpp"

namespace plantrec {

class NeighbourGrid {
 public:
  // Indexes `points` (all finite, as removeStatisticalOutliers passes them; they must outlive
  // the grid) on cells sized for about `k` neighbours per query (the cell size only sets the
  // speed: the answers are exact).
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, int k);
  // The squared distances from point i to its k nearest points (itself among them, at 0),
  // ascending, each as FLANN's L2_Simple sums it ((dx² + dy²) + dz² in float), so that sums over
  // them match PCL's bit for bit. Fewer when the cloud holds fewer points.
  void kNearestSquaredDistances(size_t i, int k, std::vector<float>& d2) const;

 private:
  struct Gaps;
  struct FarGaps;
  template <typename GapsOf>
  void visitShell(const Eigen::Vector3f& q, const Eigen::Vector3i& c, int R, const GapsOf& gaps, float kth,
                  std::vector<float>& d2) const;
  // The squared distance from q to the box of the cell at voxel v.
  float boxDistance2(const Eigen::Vector3f& q, const Eigen::Vector3i& v) const;
  void visitCell(const Eigen::Vector3f& q, uint32_t cell, std::vector<float>& d2) const;
  void visitFarCells(const Eigen::Vector3f& q, const Eigen::Vector3i& c, int R, size_t want, std::vector<float>& d2) const;
  float cell_;                          // the cells' size, m
  VoxelCells cells_;
  const std::vector<Eigen::Vector3f>& points_;  // the queries' points (the caller's)
};

}  // namespace plantrec
