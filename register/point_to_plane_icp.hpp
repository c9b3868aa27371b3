// Robust point-to-plane ICP, coarse to fine: Gauss–Newton on r = n_q · (T p − q) with a
// Geman–McClure kernel, correspondences by a voxel hash within a shrinking radius.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct IcpScale {
  double voxel = 0.01;         // downsampling of both clouds at this scale, m
  double max_distance = 0.03;  // correspondence radius, m
  int max_iterations = 30;
};

// Scales from `coarse_voxel` down by halves to `fine_voxel`, radius 3 voxels each.
std::vector<IcpScale> coarseToFine(double coarse_voxel, double fine_voxel);

struct IcpOutcome {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  int iterations = 0;
  size_t correspondences = 0;  // at the last iteration
};

// Refines `initial`. Target normals are estimated at each scale. Deterministic whatever the
// thread count (sums are taken block by block in a fixed order).
IcpOutcome refinePointToPlane(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                              const std::vector<IcpScale>& scales);

// One ICP scale on already downsampled clouds (target with normals); the building block.
IcpOutcome pointToPlaneScale(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                             const IcpScale& scale);

}  // namespace plantrec
