// Robust point-to-plane ICP at one scale: Gauss–Newton on r = n_q · (T p − q) with a
// Geman–McClure kernel, correspondences by a voxel hash within the scale's radius. gnc-icp runs
// it coarse to fine on grids it builds once.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct IcpScale {
  double voxel = 0.01;         // the grid both clouds were downsampled to, m
  double max_distance = 0.03;  // correspondence radius, m
  int max_iterations = 30;
};

struct IcpOutcome {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  int iterations = 0;
  size_t correspondences = 0;  // at the last iteration
};

// Refines `initial` on already downsampled clouds (target with normals). Deterministic whatever
// the thread count (sums are taken block by block in a fixed order).
IcpOutcome pointToPlaneScale(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                             const IcpScale& scale);

}  // namespace plantrec
