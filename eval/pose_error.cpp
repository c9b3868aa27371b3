#include "eval/pose_error.hpp"

#include <algorithm>
#include <cmath>

namespace plantrec {

PoseError poseError(const Eigen::Isometry3d& T_est, const Eigen::Isometry3d& T_truth) {
  const Eigen::Matrix3d dR = T_truth.rotation().transpose() * T_est.rotation();
  // angle = acos((tr − 1) / 2), clamped against rounding.
  const double c = std::clamp((dR.trace() - 1.0) / 2.0, -1.0, 1.0);
  PoseError e;
  e.rotation_deg = std::acos(c) * 180.0 / M_PI;
  e.translation_mm = 1000.0 * (T_est.translation() - T_truth.translation()).norm();
  return e;
}

}  // namespace plantrec
