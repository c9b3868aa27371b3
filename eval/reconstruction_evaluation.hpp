// Everything measured of a reconstruction against a scan's ground truth: the trajectory, and
// the model (mesh and cloud) in the truth's frame after the trajectory alignment.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "eval/model_error.hpp"
#include "eval/trajectory_error.hpp"

namespace plantrec {

struct ReconstructionEvaluation {
  TrajectoryError trajectory;
  // Per view of trajectory.views: the RMS distance its pose error moves the true surface by
  // (surfaceDisplacementMm, on up to 20000 of its vertices, evenly spread) — what the error does to the
  // model, without the lever of the camera's distance. Empty without a true surface.
  std::vector<double> surface_displacement_mm;
  double maxSurfaceDisplacementMm() const;
  std::optional<ModelError> mesh, cloud;
  std::optional<ModelError> ceiling_mesh, ceiling_cloud;  // the same fusion on the true poses
};

// `model_mesh` and `model_cloud` in the estimate's frame (they are aligned here).
ReconstructionEvaluation evaluateReconstruction(const std::vector<Eigen::Isometry3d>& estimate,
                                                const std::vector<Eigen::Isometry3d>& truth, const std::vector<bool>& registered,
                                                const TriangleMesh* model_mesh, const PointCloud* model_cloud,
                                                const TriangleMesh& truth_mesh);

nlohmann::json evaluationJson(const ReconstructionEvaluation& e);

}  // namespace plantrec
