// The axis of a turntable seen by a fixed camera, in that camera's frame. Two ways to find it:
// from the static, round things standing on it (pot rim, disc edge: circles about the axis),
// or, once views are registered, from the circle the camera centres describe about the plant.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct TurntableAxis {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // a point on the axis
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit, pointing up
  double radius = 0;      // of the fitted circle (static points: mean over the height slices), m
  double rms = 0;         // radial residual of its inliers, m
  size_t support = 0;     // inliers of the fit
  // T_target_source of a turn by `angle` (rad) about the axis: p' = R (p − a) + a.
  Eigen::Isometry3d turn(double angle) const;
};

struct Circle2d {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;
};
// Kåsa's algebraic fit: least squares on x² + y² + D x + E y + F = 0; centre (−D/2, −E/2),
// radius² = (D² + E²)/4 − F. Empty for fewer than 3 points or collinear points.
std::optional<Circle2d> fitCircle(const std::vector<Eigen::Vector2d>& points);

// From static points (what stayed in place between frames, floor already removed) near the
// moving plant, on vertical surfaces (normal within 17° of horizontal), in 1 cm height slices:
// RANSAC over centres proposed by 3-point circles of one slice, centred within 15 cm of the
// plant's horizontal median, scored by concentric support (per slice, the points within 5 mm
// of its median radius, which must lie in [min_radius, max_radius]); refined by a Kåsa fit
// with one centre and one constant per slice. A cone (pot wall), a cylinder (disc rim) and
// rings at any height all vote for the same axis. Deterministic (seed).
std::optional<TurntableAxis> axisFromStaticPoints(const PointCloud& static_points, const PointCloud& moving,
                                                  const Eigen::Vector3d& up, double min_radius = 0.04,
                                                  double max_radius = 0.25, uint64_t seed = 1);

// From camera centres in the plant's (the first camera's) frame: the normal of their best-fit
// plane through the centre of their fitted circle, oriented along `up`.
std::optional<TurntableAxis> axisFromCameraCentres(const std::vector<Eigen::Vector3d>& centres, const Eigen::Vector3d& up);

}  // namespace plantrec
