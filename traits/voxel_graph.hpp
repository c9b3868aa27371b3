// A plant piece as a graph: occupied voxels are the nodes (at their points' centroid), edges join
// voxels within ±reach voxels of each other, weighted by the centroids' distance; geodesic
// distances over it follow the surface (a leaf's midrib, the way from its base to its tip).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <utility>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct VoxelGraph {
  std::vector<Eigen::Vector3d> node;  // voxel centroids
  std::vector<std::vector<std::pair<uint32_t, double>>> edges;
  std::vector<uint32_t> point_node;   // per point of the cloud: its node
};

VoxelGraph buildVoxelGraph(const PointCloud& cloud, double voxel, int reach);

// Dijkstra from every source at once: per node the distance to the nearest source (infinity where
// none reaches) and its predecessor on that path (a source is its own).
void geodesics(const VoxelGraph& g, const std::vector<uint32_t>& sources, std::vector<double>& dist,
               std::vector<uint32_t>& parent);

}  // namespace plantrec
