// A pose graph over the views of a scan, solved with Ceres: SE(3) nodes (unit quaternion on
// its manifold + translation), relative-pose edges weighted by their information matrices
// under a Cauchy loss, the first view (or the known poses) fixing the gauge, the floor the
// views saw as one plane in the world (a unit normal on its sphere + offset), and a pruning
// pass that switches off edges and floor planes the solution disagrees with and solves again.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace plantrec {

struct PoseGraphEdge {
  int source = 0, target = 0;                   // views i (moved) and j
  Eigen::Isometry3d T_target_source;            // measured: maps view i's frame into view j's
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();  // (rotation, translation)
  bool loop_closure = false;
  std::string note;                             // e.g. the pairwise verdict
};

// How to solve: the same for every scan.
struct PoseGraphOptions {
  double cauchy_scale = 1.0;        // on the whitened residual
  double prune_rotation_deg = 3.0;  // an edge off the solution by more than this ...
  double prune_translation_m = 0.03;  // ... or this is switched off
  int prune_passes = 3;
  double prior_weight = 1e4;        // on a known pose's residual (rad, m)
  double floor_sigma_deg = 0.1;     // a view's floor plane against the world's
  double floor_sigma_m = 0.002;
  double floor_prune_deg = 2.0;    // a view's plane this far off the solution is not the floor
  double floor_prune_m = 0.02;
  // The world floor starts from the plane (placed with the initial poses) that most views agree
  // with within these, if at least min_floor_views do: a wall or a table some views took for the
  // floor does not start it. A floor needs at least that many views to the end, too.
  double floor_agree_deg = 5.0;
  double floor_agree_m = 0.05;
  int min_floor_views = 3;
  int max_iterations = 100;         // Ceres iterations per solve
};

// What a scan brings besides its edges.
struct PoseGraphInputs {
  std::vector<std::optional<Eigen::Isometry3d>> priors;  // known T_world_cam per view (poses.txt)
  // The floor each view saw (n·x + d = 0 in its camera frame, unit n): one plane in the world
  // for all of them. Relative poses leave a mode almost free, every camera turned alike about
  // the plant (a ring's edges barely see it); the floor pins each camera's tilt and height.
  std::vector<std::optional<Eigen::Vector4d>> floor_planes;
};

struct PoseGraphResult {
  std::vector<Eigen::Isometry3d> T_world_cam;  // optimised, in the frame of view 0 (or of the priors)
  std::vector<bool> edge_kept;
  std::vector<double> edge_rotation_error_deg, edge_translation_error_m;  // measured vs solution
  std::vector<std::vector<int>> components;   // views connected by kept edges; [0] holds view 0
  std::vector<bool> floor_kept;               // per view: its floor plane took part (to the end; min_floor_views at least)
  std::optional<Eigen::Vector4d> floor_world; // the common floor plane, when views saw one
  int iterations = 0;
  std::string solver_report;
};

// `initial` holds one T_world_cam per view. Views without kept edges to view 0's component
// keep their initial pose and are listed in their own components.
PoseGraphResult optimizePoseGraph(const std::vector<Eigen::Isometry3d>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphInputs& inputs = {}, const PoseGraphOptions& options = {});

}  // namespace plantrec
