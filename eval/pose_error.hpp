// Pose errors as DESIGN.md defines them: the rotation angle of R_gtᵀ R_est in degrees and the
// translation error in millimetres; a pair is registered when both are under thresholds.
#pragma once

#include <Eigen/Geometry>

namespace plantrec {

struct PoseError {
  double rotation_deg = 0;
  double translation_mm = 0;
  bool within(double max_deg, double max_mm) const { return rotation_deg < max_deg && translation_mm < max_mm; }
};

PoseError poseError(const Eigen::Isometry3d& T_est, const Eigen::Isometry3d& T_truth);

// The success thresholds used in tests, benchmarks and reports.
constexpr double kSuccessRotationDeg = 5.0;
constexpr double kSuccessTranslationMm = 20.0;

}  // namespace plantrec
