// The plant isolated in the world, once the views are registered: what each view kept of the room
// (a box beside the pot, a bench, a person's legs — whatever its own isolation merged with the
// plant) goes before fusion. In the world the evidence of all views is together and the floor is
// known, so the objects that stand on the floor apart from the plant come apart: clusters of
// the registered views' points above the floor, the one at the views' common focus being the
// plant (with its pot), pieces floating within its reach (leaves a thin stalk or a dropout cut
// off) kept with it.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct PlantIsolationOptions {
  // m: points this close join one object (the per-view isolation's gap,
  // ViewPreprocessingOptions::isolation_gap).
  double gap = 0.05;
  // m above the floor: points lower are floor remnants (the removed plane's band is 3 σ, up to
  // ~3 cm at 2.5 m in daylight); they join nothing, and stay only under the plant's foot.
  double floor_band = 0.03;
  // m above the floor: an object whose lowest point is lower stands on the floor; another one
  // than the plant's is not part of it.
  double ground_contact = 0.06;
  // m from the vertical through the focus: the plant's body passes this near it (the cameras aim
  // at the plant; hand-held aims wander by a few centimetres).
  double aim_radius = 0.15;
  // m: floating pieces are kept within the plant's horizontal reach plus this.
  double reach_margin = 0.10;
  // m: when no object comes this near the focus vertical, the cameras did not aim at one thing
  // (a pass along a bench): nothing is dropped.
  double max_focus_miss = 0.5;
};

struct PlantIsolationResult {
  bool applied = false;            // false: no floor, no common focus, or no object at it (every point kept)
  std::vector<std::vector<char>> keep;  // per view, per point of its cloud
  size_t points_in = 0, points_kept = 0;
  int objects = 0, objects_kept = 0;    // clusters above the floor, and those kept
  Eigen::Vector3d focus = Eigen::Vector3d::Zero();  // world: the point nearest the cameras' optical axes
  double reach_m = 0;                   // the plant's horizontal reach from the focus vertical
};

// `clouds` in their camera frames, `T_world_cam` the registered poses; `up` (unit) and `floor_d`
// the floor plane up·x + floor_d = 0 in the world. Views not `registered` keep nothing.
PlantIsolationResult isolatePlantInWorld(const std::vector<const PointCloud*>& clouds,
                                         const std::vector<Eigen::Isometry3d>& T_world_cam,
                                         const std::vector<bool>& registered, const Eigen::Vector3d& up, double floor_d,
                                         const PlantIsolationOptions& options = {});

// The point nearest (least squares) to the optical axes (z columns through the centres) of the
// given cameras; empty when they are (nearly) parallel.
std::optional<Eigen::Vector3d> opticalAxesFocus(const std::vector<Eigen::Isometry3d>& T_world_cam);

}  // namespace plantrec
