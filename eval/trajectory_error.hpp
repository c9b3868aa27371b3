// Trajectory errors: absolute trajectory error after a rigid (Umeyama) alignment of the camera
// centres, and per-view rotation and translation errors after that alignment.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "eval/pose_error.hpp"

namespace plantrec {

struct TrajectoryError {
  double ate_rmse_mm = 0;                 // camera centres, after alignment
  std::vector<PoseError> per_view;        // after alignment
  std::vector<int> views;                 // the view each per_view entry is of
  double max_rotation_deg = 0, max_translation_mm = 0;
  Eigen::Isometry3d T_truth_estimate = Eigen::Isometry3d::Identity();  // the alignment
};

// `estimate` and `truth` are T_world_cam of the same views; views with `use[i] == false`
// (e.g. unregistered) are left out of the alignment and the figures (empty: all used).
TrajectoryError trajectoryError(const std::vector<Eigen::Isometry3d>& estimate, const std::vector<Eigen::Isometry3d>& truth,
                                const std::vector<bool>& use = {});

// What each view's pose error does to the model: per view of `error.views`, the RMS distance (mm)
// by which its aligned estimate moves `points` (in the truth's world: the true plant) from where its
// true pose puts them, (T_truth_estimate · T_est) · T_true⁻¹ · p − p. A camera 1.1 m from a 30 cm
// plant that is turned 0.5° about the plant is 10 mm off but moves the plant's points by about 1 mm.
std::vector<double> surfaceDisplacementMm(const std::vector<Eigen::Isometry3d>& estimate,
                                          const std::vector<Eigen::Isometry3d>& truth, const TrajectoryError& error,
                                          const std::vector<Eigen::Vector3f>& points);

}  // namespace plantrec
