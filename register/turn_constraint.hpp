// Whether an alignment fixes the turn about the vertical axis. A small potted plant is mostly
// pot: a surface of revolution about the vertical, which fits as well turned by 10° as not —
// only the leaves say which turn is right, and at 6–10 mm of daylight noise they may not.
// Such an alignment scores well on every other figure (inlier ratio, overlap, free space), at
// the right turn and at a wrong one alike.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "capture/point_cloud.hpp"
#include "register/alignment_quality.hpp"
#include "register/registration_result.hpp"

namespace plantrec {

// 1 − max(n(+δ), n(−δ)) / n(0): n the inliers (within options.inlier_distance) of the moved
// source turned by δ (options.turn_probe_deg) about a vertical line (along `up`, in the target's frame) near the plant's axis —
// the freest of a grid of them, ±12 cm about the plant's axis (`plant_axis_point`, in the target's
// frame) where it is known, else about the target points' horizontal median. Near 1: a turn
// of δ loses most inliers; near 0: there is a vertical about which the alignment turns freely;
// below 0: a turn gains inliers (the pose is not even at the nearest optimum).
// Empty when fewer than options.min_inliers coincide at δ = 0. The search stops at the
// first vertical that brings it below `stop_below` (the value returned is then that one's).
std::optional<double> turnSharpness(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                                     const Eigen::Vector3d& up_in_target, const QualityOptions& options,
                                     const std::optional<Eigen::Vector3d>& plant_axis_point = std::nullopt,
                                     double stop_below = -1e9);

// Makes a result that is not failed uncertain (TurnUnconstrained), `why` its reason.
void markTurnUnconstrained(RegistrationResult& r, const std::string& why);

// Sets r.turn_sharpness; a result that is not failed becomes uncertain (TurnUnconstrained)
// when it is below options.min_turn_sharpness.
void checkTurnConstraint(const PointCloud& source, const PointCloud& target, const Eigen::Vector3d& up_in_target,
                         const std::optional<Eigen::Vector3d>& plant_axis_point, const QualityOptions& options,
                         RegistrationResult& r);

}  // namespace plantrec
