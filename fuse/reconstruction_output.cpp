#include "fuse/reconstruction_output.hpp"

#include <nlohmann/json.hpp>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "capture/surface_model.hpp"
#include "capture/trajectory.hpp"

namespace plantrec {

nlohmann::json reconstructionReport(const Reconstruction& rec, const Scan& scan) {
  nlohmann::json j;
  j["scan"] = scan.root.string();
  j["layout"] = layoutName(scan.layout);
  j["views"] = scan.frames.size();
  j["turntable_detected"] = rec.turntable;
  j["floor_views"] = rec.floor_views;
  std::vector<double> T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.push_back(rec.frame.T_plant_world.matrix()(r, c));
  j["frame"] = {{"name", rec.frame.up == UpSource::Floor ? "plant" : rec.frame.up == UpSource::KnownPoses ? "known poses" : "first camera"},
                {"up_from", upSourceName(rec.frame.up)},
                {"units", "metres"},
                {"T_frame_firstcam", T}};
  std::vector<int> unregistered;
  for (size_t i = 0; i < rec.registered.size(); ++i)
    if (!rec.registered[i]) unregistered.push_back(int(i));
  j["unregistered_views"] = unregistered;
  j["components"] = rec.components;
  auto& times = j["times"] = nlohmann::json::object();
  for (const auto& t : rec.times) times[t.stage] = t.seconds;
  auto& edges = j["edges"] = nlohmann::json::array();
  for (const auto& e : rec.edges) {
    nlohmann::json ej{{"source", e.edge.source},
                      {"target", e.edge.target},
                      {"loop_closure", e.edge.loop_closure},
                      {"kept", e.kept},
                      {"injected", e.injected},
                      {"verdict", e.injected ? "injected" : verdictName(e.pairwise.verdict)}};
    if (!e.injected) {
      ej["inlier_ratio"] = e.pairwise.inlier_ratio;
      ej["inlier_rmse_mm"] = 1000 * e.pairwise.inlier_rmse;
      ej["overlap"] = e.pairwise.overlap;
      ej["free_space_violation"] = e.pairwise.free_space_violation;
      ej["stability"] = e.pairwise.stability;
      ej["seconds"] = e.pairwise.totalSeconds();
    }
    edges.push_back(ej);
  }
  j["warnings"] = rec.warnings;
  j["cloud_points"] = rec.cloud.size();
  j["mesh_triangles"] = rec.mesh.triangles.size();
  return j;
}

void writeReconstruction(const std::filesystem::path& out, const Reconstruction& rec, const Scan& scan,
                         const nlohmann::json* evaluation, const nlohmann::json* provenance) {
  std::filesystem::create_directories(out);
  writeRedwoodLog(out / "trajectory.log", rec.T_world_cam);
  if (!rec.cloud.empty()) writePlyCloud(out / "cloud.ply", rec.cloud);
  if (!rec.mesh.triangles.empty()) {
    writePlyMesh(out / "mesh.ply", rec.mesh);
    SurfaceModel model;
    model.addPart("plant", rec.mesh, {});
    writeGlb(out / "mesh.glb", model);
  }
  nlohmann::json report = reconstructionReport(rec, scan);
  if (evaluation) report["evaluation"] = *evaluation;
  if (provenance) report["plantrec"] = *provenance;
  writeFileAtomic(out / "report.json", report.dump(2) + "\n");
}

}  // namespace plantrec
