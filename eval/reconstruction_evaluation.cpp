#include "eval/reconstruction_evaluation.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace plantrec {
namespace {

// Enough vertices to measure a rigid motion of the surface by: evenly through the list.
constexpr size_t kSurfaceSamples = 20000;
std::vector<Eigen::Vector3f> surfaceSamples(const TriangleMesh& m) {
  std::vector<Eigen::Vector3f> out;
  const size_t step = std::max<size_t>(1, m.vertices.size() / kSurfaceSamples);
  for (size_t k = 0; k < m.vertices.size(); k += step) out.push_back(m.vertices[k]);
  return out;
}

}  // namespace

double ReconstructionEvaluation::maxSurfaceDisplacementMm() const {
  return surface_displacement_mm.empty() ? 0.0 : *std::max_element(surface_displacement_mm.begin(), surface_displacement_mm.end());
}

ReconstructionEvaluation evaluateReconstruction(const std::vector<Eigen::Isometry3d>& est,
                                                const std::vector<Eigen::Isometry3d>& truth, const std::vector<bool>& registered,
                                                const TriangleMesh* mesh, const PointCloud* cloud, const TriangleMesh& truth_mesh) {
  ReconstructionEvaluation e;
  e.trajectory = trajectoryError(est, truth, registered);
  if (!truth_mesh.vertices.empty() && e.trajectory.per_view.size() >= 2)
    e.surface_displacement_mm = surfaceDisplacementMm(est, truth, e.trajectory, surfaceSamples(truth_mesh));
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
  if (!e.surface_displacement_mm.empty()) j["trajectory"]["max_surface_displacement_mm"] = e.maxSurfaceDisplacementMm();
  auto& per = j["trajectory"]["per_view"] = nlohmann::json::array();
  for (size_t k = 0; k < e.trajectory.per_view.size(); ++k) {
    const PoseError& p = e.trajectory.per_view[k];
    per.push_back({{"view", e.trajectory.views[k]}, {"rotation_deg", p.rotation_deg}, {"translation_mm", p.translation_mm}});
    if (k < e.surface_displacement_mm.size()) per.back()["surface_displacement_mm"] = e.surface_displacement_mm[k];
  }
  if (e.mesh) j["mesh"] = modelJson(*e.mesh);
  if (e.cloud) j["cloud"] = modelJson(*e.cloud);
  if (e.ceiling_mesh) j["ceiling_mesh"] = modelJson(*e.ceiling_mesh);
  if (e.ceiling_cloud) j["ceiling_cloud"] = modelJson(*e.ceiling_cloud);
  return j;
}

}  // namespace plantrec
