#include "fuse/reconstruction_output.hpp"

#include <nlohmann/json.hpp>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "capture/surface_model.hpp"
#include "capture/trajectory.hpp"

namespace plantrec {
namespace {

// Pairwise registrations: the pose graph's edges (`graph`: with `kept`) or the pairs rejected
// before it.
enum class EdgeList { PoseGraph, Rejected };
nlohmann::json edgesJson(const std::vector<ReconstructionEdge>& list, EdgeList which) {
  const bool graph = which == EdgeList::PoseGraph;
  auto edges = nlohmann::json::array();
  for (const auto& e : list) {
    nlohmann::json ej{{"source", e.edge.source},
                      {"target", e.edge.target},
                      {"loop_closure", e.edge.loop_closure},
                      {"verdict", e.origin == EdgeOrigin::Given ? "given" : verdictName(e.pairwise.verdict)}};
    if (graph) {
      ej["kept"] = e.kept, ej["given"] = e.origin == EdgeOrigin::Given;
      ej["cycles"] = e.cycles, ej["failed_cycles"] = e.failed_cycles, ej["cycle_inconsistent"] = e.cycle_inconsistent;
    }
    if (e.origin == EdgeOrigin::Registered) {
      ej["cause"] = verdictReasonName(e.pairwise.cause);
      auto doubts = nlohmann::json::array();
      for (VerdictReason d : e.pairwise.doubts) doubts.push_back(verdictReasonName(d));
      ej["doubts"] = doubts;
      ej["reason"] = e.pairwise.reason;
      ej["rotation_deg"] = Eigen::AngleAxisd(e.pairwise.T_target_source.rotation()).angle() * 180 / M_PI;
      ej["inlier_ratio"] = e.pairwise.inlier_ratio;
      ej["inlier_rmse_mm"] = 1000 * e.pairwise.inlier_rmse;
      ej["overlap"] = e.pairwise.overlap;
      ej["free_space_violation"] = e.pairwise.free_space_violation;
      ej["stability"] = e.pairwise.stability;
      ej["turn_sharpness"] = e.pairwise.turn_sharpness ? nlohmann::json(*e.pairwise.turn_sharpness) : nlohmann::json();
      ej["seconds"] = e.pairwise.totalSeconds();
    }
    edges.push_back(ej);
  }
  return edges;
}

}  // namespace

std::string frameDescription(UpSource up) {
  switch (up) {
    case UpSource::Floor: return "plant (z up from the floor, origin on the floor under the plant, x towards the model's first view)";
    case UpSource::KnownPoses: return "the known poses' (poses.txt)";
    case UpSource::None: break;
  }
  return "the model's first camera (x right, y down, z forward)";
}

nlohmann::json reconstructionReport(const Reconstruction& rec, const Scan& scan) {
  nlohmann::json j;
  j["scan"] = scan.root.string();
  j["layout"] = layoutName(scan.layout);
  j["views"] = scan.frames.size();
  j["turntable_detected"] = rec.turntable;
  j["registered_on_surroundings"] = rec.registered_on_surroundings;
  j["floor_views"] = rec.floor_views;
  auto& noise = j["depth_noise_mm"] = nlohmann::json::array();
  for (const auto& z : rec.depth_noise) noise.push_back(z ? nlohmann::json(1000 * *z) : nlohmann::json(nullptr));
  j["range_offset_mm"] = 1000 * scan.range_offset;
  std::vector<double> T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T.push_back(rec.frame.T_plant_world.matrix()(r, c));
  j["frame"] = {{"name", rec.frame.up == UpSource::Floor ? "plant" : rec.frame.up == UpSource::KnownPoses ? "known poses" : "first camera"},
                {"description", frameDescription(rec.frame.up)},
                {"up_from", upSourceName(rec.frame.up)},
                {"units", "metres"},
                {"T_frame_firstcam", T}};
  std::vector<int> unregistered;
  for (size_t i = 0; i < rec.registered.size(); ++i)
    if (!rec.registered[i]) unregistered.push_back(int(i));
  j["unregistered_views"] = unregistered;
  j["components"] = rec.components;
  auto& dropped = j["dropped_views"] = nlohmann::json::array();
  for (const auto& d : rec.diagnosis.dropped) dropped.push_back({{"view", d.view}, {"group", d.group}, {"reason", d.reason}});
  j["coverage"] = {{"surface_seen_once_share", rec.coverage.seenOnceShare()}};
  j["cycle_check"] = {{"triangles", rec.cycle_check.triangles},
                      {"failed_triangles", rec.cycle_check.failed},
                      {"tolerance_deg", rec.cycle_check.max_rotation_deg},
                      {"tolerance_mm", 1000 * rec.cycle_check.max_translation_m}};
  auto& disagreeing = j["left_out_after_pose_graph"] = nlohmann::json::array();
  for (const auto& d : rec.disagreeing)
    disagreeing.push_back({{"view", d.view}, {"free_space_violation", d.free_space}, {"neighbours", d.neighbours}});
  const PlantIsolationResult& iso = rec.isolation;
  j["isolation"] = {{"applied", iso.applied},
                    {"points_in", iso.points_in},
                    {"points_kept", iso.points_kept},
                    {"objects", iso.objects},
                    {"objects_kept", iso.objects_kept},
                    {"reach_m", iso.reach_m}};
  j["crop"] = {{"applied", rec.crop.applied},
               {"points_in", rec.crop.points_in},
               {"points_kept", rec.crop.points_kept},
               {"triangles_in", rec.crop.triangles_in},
               {"triangles_kept", rec.crop.triangles_kept}};
  if (rec.diagnosis.neighbour_angle_deg)
    j["neighbours"] = {{"angle_deg", *rec.diagnosis.neighbour_angle_deg}, {"overlap", rec.diagnosis.neighbour_overlap.value_or(0)}};
  j["advice"] = rec.diagnosis.advice;
  auto& times = j["times"] = nlohmann::json::object();
  for (const auto& t : rec.times) times[t.stage] = t.seconds;
  j["edges"] = edgesJson(rec.edges, EdgeList::PoseGraph);
  j["rejected_pairs"] = edgesJson(rec.rejected, EdgeList::Rejected);
  j["warnings"] = rec.warnings;
  j["cloud_points"] = rec.cloud.size();
  if (rec.green_share) j["green_share"] = *rec.green_share;
  j["mesh_triangles"] = rec.mesh.triangles.size();
  return j;
}

void writeReconstruction(const std::filesystem::path& out, const Reconstruction& rec, const Scan& scan,
                         const nlohmann::json* evaluation, const nlohmann::json* provenance) {
  std::filesystem::create_directories(out);
  writeRedwoodLog(out / "trajectory.log", rec.T_world_cam);
  const std::string frame = frameDescription(rec.frame.up);
  if (!rec.cloud.empty()) writePlyCloud(out / "cloud.ply", rec.cloud, frame);
  if (!rec.mesh.triangles.empty()) {
    writePlyMesh(out / "mesh.ply", rec.mesh, frame);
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
