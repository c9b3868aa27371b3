// After the pose graph, each registered view is aligned again onto the views that overlap it,
// placed with the graph's poses: one model that averages their noise, where the pairwise
// edges each saw one other view. A multi-view ICP (as in Pulli's "multiview registration"),
// Jacobi style: every correction of a round is measured from the same poses, then all are applied.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

// The angle between two cameras' optical axes (their z columns), degrees: views closer than a
// few tens of degrees overlap (loop-closure candidates, the refinement's model).
double opticalAxisAngleDeg(const Eigen::Isometry3d& T_world_a, const Eigen::Isometry3d& T_world_b);

struct MultiviewRefinementOptions {
  // Two rounds onto the views within 90° (one round within 50° before): bench fuse, 2x noise,
  // worst view 2.16 -> 1.71 mm, ATE 1.40 -> 1.17 mm; other scans within ±0.15 mm; +0.5 s.
  int rounds = 2;                   // 0: no refinement
  int max_iterations = 10;          // ICP per view and round
  double voxel = 0.003;             // grid of the views (with their normals), m
  double max_distance = 0.009;      // correspondence radius, m
  double overlap_max_angle_deg = 90;  // views whose optical axes are closer overlap
  // A correction larger than this is not a refinement: the view keeps the graph's pose.
  double max_correction_deg = 1.0;
  double max_correction_m = 0.01;
  bool fix_first = true;            // the first registered view holds the gauge (no known poses)
};

struct MultiviewRefinementResult {
  std::vector<Eigen::Isometry3d> T_world_cam;
  int corrections_rejected = 0;     // over all rounds
};

// `clouds` (one per view, in its camera frame, with normals); only `registered` views take part.
MultiviewRefinementResult refineViewsAgainstModel(const std::vector<const PointCloud*>& clouds,
                                                  const std::vector<Eigen::Isometry3d>& T_world_cam,
                                                  const std::vector<bool>& registered,
                                                  const MultiviewRefinementOptions& options);

}  // namespace plantrec
