// Where a plant stands in one view: a point on its vertical axis, on the floor, in the camera's
// frame. Two views of a plant on the floor then differ by a turn about that axis (the one
// unknown a sweep can search: register/pose_hypotheses.hpp), whatever their baseline.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "capture/point_cloud.hpp"

namespace plantrec {

// From the plant's base: its points 10 cm above its lowest or less (the pot, or the stem where
// there is no pot) and 20 cm or less from its median horizontal position (a box the isolation
// merged with it stands to one side; where leaves arching towards the camera leave none that
// near it, those of the base's largest cluster, 5 cm gaps, instead). Across the view, the median of their horizontal positions;
// along it, the median pushed away from the camera by √3/4 of their width across: a camera sees
// the near half of a round pot, and that half-cylinder's median depth, sampled evenly across
// the image, lies r·cos 30° = (√3/4)·(2r) in front of its axis. Empty for fewer than 30 base
// points or a camera looking straight down. `floor`: n·x + d = 0, n the unit up (camera above).
std::optional<Eigen::Vector3d> plantAxisPoint(const PointCloud& plant, const Eigen::Vector4d& floor);

}  // namespace plantrec
