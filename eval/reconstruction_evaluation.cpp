#include "eval/reconstruction_evaluation.hpp"

#include <nlohmann/json.hpp>

namespace plantrec {

ReconstructionEvaluation evaluateReconstruction(const std::vector<Eigen::Isometry3d>& est,
                                                const std::vector<Eigen::Isometry3d>& truth, const std::vector<bool>& registered,
                                                const TriangleMesh* mesh, const PointCloud* cloud, const TriangleMesh& truth_mesh) {
  ReconstructionEvaluation e;
  e.trajectory = trajectoryError(est, truth, registered);
  const Eigen::Isometry3d A = e.trajectory.T_truth_estimate;
  if (mesh && !mesh->vertices.empty()) {
    PointCloud v;
    v.points = mesh->vertices;
    v.transform(A);
    e.mesh = modelError(v, truth_mesh);
  }
  if (cloud && !cloud->empty()) {
    PointCloud c = *cloud;
    c.transform(A);
    e.cloud = modelError(c, truth_mesh);
  }
  return e;
}

namespace {
nlohmann::json modelJson(const ModelError& m) {
  nlohmann::json j;
  j["chamfer_mm"] = m.chamfer_mm;
  j["model_points"] = m.model_points;
  j["truth_samples"] = m.truth_samples;
  for (const auto& s : m.scores)
    j["tau_" + std::to_string(int(s.tau_mm)) + "mm"] = {{"precision", s.precision}, {"recall", s.recall}, {"f_score", s.f}};
  return j;
}
}  // namespace

nlohmann::json evaluationJson(const ReconstructionEvaluation& e) {
  nlohmann::json j;
  j["trajectory"]["ate_rmse_mm"] = e.trajectory.ate_rmse_mm;
  j["trajectory"]["max_rotation_error_deg"] = e.trajectory.max_rotation_deg;
  j["trajectory"]["max_translation_error_mm"] = e.trajectory.max_translation_mm;
  auto& per = j["trajectory"]["per_view"] = nlohmann::json::array();
  for (size_t k = 0; k < e.trajectory.per_view.size(); ++k) {
    const PoseError& p = e.trajectory.per_view[k];
    per.push_back({{"view", e.trajectory.views[k]}, {"rotation_deg", p.rotation_deg}, {"translation_mm", p.translation_mm}});
  }
  if (e.mesh) j["mesh"] = modelJson(*e.mesh);
  if (e.cloud) j["cloud"] = modelJson(*e.cloud);
  if (e.ceiling_mesh) j["ceiling_mesh"] = modelJson(*e.ceiling_mesh);
  if (e.ceiling_cloud) j["ceiling_cloud"] = modelJson(*e.ceiling_cloud);
  return j;
}

}  // namespace plantrec
