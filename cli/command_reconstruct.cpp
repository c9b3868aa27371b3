// plantrec reconstruct SCAN -o OUT, and plantrec evaluate OUT --truth SCAN/groundtruth.
#include <algorithm>
#include <cstdlib>
#include <optional>
#include <unistd.h>

#include <chrono>
#include <future>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "capture/surface_model.hpp"
#include "capture/trajectory.hpp"
#include "cli/commands.hpp"
#include "traits/traits_output.hpp"
#include "eval/reconstruction_evaluation.hpp"
#include "fuse/reconstruction.hpp"
#include "fuse/reconstruction_output.hpp"
#include "report/batch_summary.hpp"
#include "report/reconstruction_report.hpp"

namespace plantrec::cli {
namespace {

struct ReconstructArgs {
  ScanArgument scan;
  std::string output, method = "gnc-icp";
  // Defaults from the library: one source of truth.
  double voxel = ReconstructionOptions{}.registration.voxel, fine_voxel = ReconstructionOptions{}.registration.fine_voxel,
         tsdf_voxel = TsdfOptions{}.voxel, truncation = TsdfOptions{}.truncation, max_depth = ReconstructionOptions{}.max_depth;
  uint64_t seed = RegistrationOptions{}.seed;
  int mesh_min_views = ReconstructionOptions{}.mesh_min_views;
  double decimate = ReconstructionOptions{}.mesh_decimation_cell;
  double depth_smoothing = ReconstructionOptions{}.preprocessing.depth_smoothing_in_sigmas;
  bool no_ceiling = false, no_isolate = false, static_background = false, keep_plane = false, no_axis_restore = false, no_floor = false;
  std::string crop, crop_frame = "model";
};

// --crop xmin,ymin,zmin,xmax,ymax,zmax in the frame --crop-frame names.
std::optional<ModelCrop> cropOf(const ReconstructArgs& a) {
  if (a.crop.empty()) return std::nullopt;
  const auto v = parseNumberList(a.crop, 6, "--crop");
  for (int k = 0; k < 3; ++k)
    if (!(v[size_t(k)] < v[size_t(k) + 3]))
      throw CLI::ValidationError("--crop", "each minimum must be below its maximum (xmin,ymin,zmin,xmax,ymax,zmax)");
  ModelCrop c;
  c.box = Eigen::AlignedBox3f(Eigen::Vector3d(v[0], v[1], v[2]).cast<float>(), Eigen::Vector3d(v[3], v[4], v[5]).cast<float>());
  c.frame = a.crop_frame == "first-view" ? CropFrame::FirstView : CropFrame::Model;
  return c;
}

// The views' measured depth noise: median and range (a Kinect v2 indoors about 2 mm, in a
// daylight greenhouse 6-10 mm).
void printDepthNoise(const Reconstruction& rec) {
  std::vector<double> mm;
  for (const auto& z : rec.depth_noise)
    if (z) mm.push_back(1000 * *z);
  if (mm.empty()) return;
  std::sort(mm.begin(), mm.end());
  std::printf("  depth noise    %.1f mm (views %.1f-%.1f; indoors about 2, a daylight greenhouse 6-10)\n", mm[mm.size() / 2], mm.front(),
              mm.back());
}

void printModel(const char* name, const ModelError& m) {
  std::printf("  %-14s chamfer %.2f mm", name, m.chamfer_mm);
  for (const auto& s : m.scores) std::printf(" | F@%.0fmm %.3f (P %.3f R %.3f)", s.tau_mm, s.f, s.precision, s.recall);
  std::printf("\n");
}

// What the worst view's pose error does to the true surface (RMS), when there is one.
std::string surfaceText(const ReconstructionEvaluation& e) {
  if (e.surface_displacement_mm.empty()) return "";
  char b[96];
  std::snprintf(b, sizeof b, "; on the true surface the worst view is %.2f mm off (RMS)", e.maxSurfaceDisplacementMm());
  return b;
}

void printEvaluation(const ReconstructionEvaluation& e) {
  // One registered view is its own alignment: no error to report.
  if (e.trajectory.per_view.size() < 2)
    std::printf("ground truth\n  trajectory     %zu registered view(s): too few to measure a trajectory error\n",
                e.trajectory.per_view.size());
  else
    std::printf("ground truth\n  trajectory     ATE %.2f mm over %zu views, worst view %.3f deg / %.2f mm%s\n",
                e.trajectory.ate_rmse_mm, e.trajectory.per_view.size(), e.trajectory.max_rotation_deg,
                e.trajectory.max_translation_mm, surfaceText(e).c_str());
  if (!e.mesh && !e.cloud) std::printf("  model          no ground-truth surface (mesh.ply or mesh.glb): trajectory only\n");
  if (e.mesh) printModel("mesh", *e.mesh);
  if (e.cloud) printModel("cloud", *e.cloud);
  if (e.ceiling_mesh) printModel("ceiling mesh", *e.ceiling_mesh);  // the same fusion on the true poses
  if (e.ceiling_cloud) printModel("ceiling cloud", *e.ceiling_cloud);
}

// The ground-truth surface in `dir`, if it has one: a trajectory alone (Redwood, TUM) is
// ground truth for the poses only.
std::optional<TriangleMesh> truthMesh(const std::filesystem::path& dir) {
  if (dir.empty()) return std::nullopt;
  if (std::filesystem::exists(dir / "mesh.ply")) return readPlyMesh(dir / "mesh.ply");
  if (std::filesystem::exists(dir / "mesh.glb")) return loadSurfaceModel(dir / "mesh.glb").mesh;
  return std::nullopt;
}

// What `reconstruct` prints after the work: views and the groups they fell into, edges, frame,
// times, model, warnings and advice, then the evaluation against ground truth.
void printReconstructionSummary(const std::string& folder, const Scan& scan, const Reconstruction& rec, double reconstruction_s,
                                double total_s, const ReconstructionEvaluation* ev) {
  int kept = 0, rejected = 0, loops = 0;
  for (const auto& e : rec.edges) (e.kept ? kept : rejected)++, loops += e.edge.loop_closure;
  std::printf("reconstruction of %s (%s%s)\n", folder.c_str(), layoutName(scan.layout), rec.turntable ? ", turntable" : "");
  std::printf("  views          %zu, registered %zu%s\n", scan.frames.size(), rec.components[0].size(),
              rec.components.size() > 1 ? (": the model is views " + viewList(rec.components[0])).c_str() : "");
  // One line per reason: the groups that share it (single views, mostly) together.
  std::vector<std::pair<std::string, std::vector<int>>> left_out;
  for (const auto& d : rec.diagnosis.dropped) {
    auto it = std::find_if(left_out.begin(), left_out.end(), [&](const auto& l) { return l.first == d.reason; });
    if (it == left_out.end()) left_out.push_back({d.reason, {d.view}});
    else it->second.push_back(d.view);
  }
  for (const auto& [reason, views] : left_out)
    std::printf("  left out       views %s: %s\n", viewList(views).c_str(), reason.c_str());
  std::printf("  edges          %zu (%d loop closures): %d kept, %d rejected by the pose graph; %zu pairs rejected before it\n",
              rec.edges.size(), loops, kept, rejected, rec.rejected.size());
  for (const auto& e : rec.edges)
    if (!e.kept) {
      const auto with = std::find_if(rec.disagreeing.begin(), rec.disagreeing.end(), [&](const ViewDisagreement& d) {
        return d.view == e.edge.source || d.view == e.edge.target;
      });
      std::printf("    rejected     %d -> %d%s%s\n", e.edge.source, e.edge.target, e.origin == EdgeOrigin::Given ? " (given)" : "",
                  with == rec.disagreeing.end() ? "" : (" (with view " + std::to_string(with->view) + ", left out)").c_str());
    }
  if (rec.diagnosis.neighbour_angle_deg)
    std::printf("  neighbours     about %.0f deg apart, %.0f %% overlap (median of the pairs in frame order)\n",
                *rec.diagnosis.neighbour_angle_deg, 100 * rec.diagnosis.neighbour_overlap.value_or(0));
  printDepthNoise(rec);
  if (scan.range_offset != 0)
    std::printf("  range offset   %+.1f mm along each ray (the camera's calibration, --range-offset or scan.json)\n",
                1000 * scan.range_offset);
  std::printf("  floor          %s\n", rec.floor_views > 0 ? ("one plane for " + std::to_string(rec.floor_views) + " views in the pose graph").c_str()
                                                            : "not used (turntable, no floor seen, or --no-floor)");
  if (rec.isolation.applied)
    std::printf("  plant          %d of %d objects above the floor kept (%.0f %% of the registered views' points), reaching "
                "%.2f m from the views' focus\n",
                rec.isolation.objects_kept, rec.isolation.objects,
                100.0 * double(rec.isolation.points_kept) / double(std::max<size_t>(1, rec.isolation.points_in)), rec.isolation.reach_m);
  if (rec.crop.applied)
    std::printf("  crop           kept %zu of %zu cloud points, %zu of %zu mesh triangles (--crop)\n", rec.crop.points_kept,
                rec.crop.points_in, rec.crop.triangles_kept, rec.crop.triangles_in);
  std::printf("  frame          %s%s\n", frameDescription(rec.frame.up).c_str(),
              rec.frame.up == UpSource::None ? ": no floor to find up by" : "");
  std::printf("  time           %.2f s:", reconstruction_s);
  for (const auto& t : rec.times) std::printf(" %s %.2f;", t.stage.c_str(), t.seconds);
  std::printf(" then %s%.2f s", ev ? "evaluation + writing " : "writing ",
              total_s - reconstruction_s);
  std::printf("\n  model          %zu cloud points, %zu mesh triangles; %.0f %% of the surface seen by one view only", rec.cloud.size(),
              rec.mesh.triangles.size(), 100 * rec.coverage.seenOnceShare());
  if (rec.green_share) std::printf("; %.0f %% of the points plant-green (excess green)", 100 * *rec.green_share);
  std::printf("\n");
  for (const auto& w : rec.warnings) std::printf("  warning        %s\n", w.c_str());
  for (const auto& w : rec.diagnosis.advice) std::printf("  advice         %s\n", w.c_str());
  if (ev) printEvaluation(*ev);
}

// A model is two or more registered views fused into something: with fewer, the folder holds
// what could be made (the report says why) and the run exits kExitNoResult.
std::optional<std::string> whyNoModel(const Reconstruction& rec) {
  if (rec.components.empty() || rec.components[0].size() < 2)
    return std::string("no two views registered to each other: no model of the plant");
  if (rec.cloud.empty()) return std::string("the registered views left nothing of a plant to fuse");
  return std::nullopt;
}

// complete.json, the last file of a reconstruction folder: a batch engine trusts a folder that has it.
void writeCompletionMarker(const std::filesystem::path& folder, const std::optional<std::string>& no_model) {
  nlohmann::json m{{"status", runOutcomeName(no_model ? RunOutcome::NoModel : RunOutcome::Model)},
                   {"exit_code", no_model ? kExitNoResult : kExitOk},
                   {"plantrec_version", kVersion}};
  if (no_model) m["reason"] = *no_model;
  writeFileAtomic(folder / "complete.json", m.dump(2) + "\n");
}

// The errors against ground truth (poses; the model where the truth has a surface; the ceiling
// when it was fused), or nothing without true poses.
std::optional<ReconstructionEvaluation> evaluate(const Reconstruction& rec, const std::vector<Eigen::Isometry3d>& truth,
                                                 const TriangleMesh* gt_mesh) {
  if (truth.empty()) return std::nullopt;
  const TriangleMesh none;
  const TriangleMesh& gt = gt_mesh ? *gt_mesh : none;  // not read without a surface
  ReconstructionEvaluation ev = evaluateReconstruction(rec.T_world_cam, truth, rec.registered, gt_mesh ? &rec.mesh : nullptr,
                                                       gt_mesh ? &rec.cloud : nullptr, gt);
  if (rec.ceiling) {
    const auto c = evaluateReconstruction(truth, truth, {}, &rec.ceiling->mesh, &rec.ceiling->cloud, gt);
    ev.ceiling_mesh = c.mesh;
    ev.ceiling_cloud = c.cloud;
  }
  return ev;
}

// The traits, where the model stands upright on its floor (the plant frame): traits.json and
// organs.ply in `folder`; nothing, and why in `why_not`, where they cannot be measured.
std::optional<PlantMeasurement> writeTraits(const Reconstruction& rec, const std::filesystem::path& folder, std::string& why_not) {
  if (rec.frame.up == UpSource::None) {
    why_not = "no floor to find up by: the traits need the plant frame";
    return std::nullopt;
  }
  try {
    const PointCloud model = measurementPoints(rec.mesh, rec.cloud);
    PlantMeasurement traits = measurePlant(model);
    writeTraitsJson(folder / "traits.json", traits, rec.mesh.triangles.empty() ? "cloud.ply" : "mesh.ply");
    writeOrgansPly(folder / "organs.ply", model, traits.organs);
    return traits;
  } catch (const std::invalid_argument& e) {
    why_not = e.what();
    return std::nullopt;
  }
}

void runReconstruct(const ReconstructArgs& a) {
  refuseOutputOverInput(a.output, a.scan.folder);
  if (a.truncation < 2 * a.tsdf_voxel)
    throw CLI::ValidationError("--truncation", "must be at least twice --tsdf-voxel (" + std::to_string(a.tsdf_voxel) + " m)");
  const Scan scan = a.scan.open();
  OutputFolder out_folder(a.output, "report.json");  // refuses a folder of something else before any work
  ReconstructionOptions o;
  o.registration.method = registrationMethodFromName(a.method);
  o.registration.voxel = a.voxel;
  o.registration.fine_voxel = a.fine_voxel;
  o.registration.seed = a.seed;
  o.tsdf.voxel = a.tsdf_voxel;
  o.tsdf.truncation = a.truncation;
  o.max_depth = a.max_depth;
  if (a.static_background) o.static_background = true;
  o.floor_in_model = a.keep_plane;  // found and kept out of registration all the same
  if (a.no_isolate) o.preprocessing.isolate_plant = false;
  o.crop = cropOf(a);
  o.preprocessing.depth_smoothing_in_sigmas = a.depth_smoothing;
  o.mesh_min_views = a.mesh_min_views;
  o.mesh_decimation_cell = a.decimate;
  o.restore_axis = !a.no_axis_restore;
  o.floor_constraints = !a.no_floor;
  std::string last;
  const bool terminal = isatty(fileno(stderr));
  o.progress = [&](const std::string& stage, int done, int total) {
    if (quiet()) return;
    if (!terminal) {  // a log file: one line per finished stage, no carriage returns
      if (done == total) std::fprintf(stderr, "  %-14s %d/%d\n", stage.c_str(), done, total);
      return;
    }
    if (stage != last && !last.empty()) std::fprintf(stderr, "\n");
    last = stage;
    std::fprintf(stderr, "\r  %-14s %d/%d", stage.c_str(), done, total);
  };
  // With ground truth, the ceiling (the same fusion on the true poses) comes with the run.
  std::vector<Eigen::Isometry3d> truth;
  if (scan.hasTruthPoses())
    for (const auto& f : scan.frames) truth.push_back(*f.T_world_cam_truth);
  const std::optional<TriangleMesh> gt_mesh = truth.empty() ? std::nullopt : truthMesh(scan.groundtruth_dir);
  const bool with_ceiling = gt_mesh && !a.no_ceiling;
  const auto start = std::chrono::steady_clock::now();
  const Reconstruction rec = reconstructScan(scan, o, ReconstructionInputs{{}, with_ceiling ? std::optional(truth) : std::nullopt});
  const double reconstruction_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (terminal && !quiet()) std::fprintf(stderr, "\n");
  const std::optional<ReconstructionEvaluation> ev = evaluate(rec, truth, gt_mesh ? &*gt_mesh : nullptr);
  nlohmann::json evj;
  if (ev) evj = evaluationJson(*ev);
  const nlohmann::json provenance{
      {"version", kVersion},
      {"command_line", commandLine()},
      {"options", {{"method", a.method}, {"voxel_m", a.voxel}, {"fine_voxel_m", a.fine_voxel}, {"tsdf_voxel_m", a.tsdf_voxel},
                   {"depth_smoothing_sigmas", a.depth_smoothing}, {"truncation_m", a.truncation}, {"max_depth_m", a.max_depth}, {"mesh_min_views", a.mesh_min_views}, {"mesh_decimation_cell_m", a.decimate},
                   {"seed", a.seed}, {"isolate_plant", !a.no_isolate}, {"floor_in_model", a.keep_plane}, {"crop", a.crop}, {"crop_frame", a.crop_frame},
                   {"floor_constraints", !a.no_floor}, {"ceiling", !a.no_ceiling}}}};
  // The traits are measured and written, and the report's pictures rendered, while the model is
  // written (all only read `rec`, and write files of their own): 24-view sugarcane, writing
  // 2.9 -> 2.4 s (traits); with the pictures beside them, a low-quality BVH for them, the
  // traits' voxel graph swept by rows and PLY types decoded once: 1.6 -> 0.9 s.
  std::string no_traits;
  auto measuring = std::async(std::launch::async, [&] { return writeTraits(rec, out_folder.path(), no_traits); });
  auto picturing = std::async(std::launch::async, [&] { return renderModelPictures(rec.mesh); });
  writeReconstruction(out_folder.path(), rec, scan, ev ? &evj : nullptr, &provenance);
  const std::optional<PlantMeasurement> traits = measuring.get();
  writeReconstructionReportHtml(out_folder.path(), rec.mesh, picturing.get());
  const std::optional<std::string> no_model = whyNoModel(rec);
  writeCompletionMarker(out_folder.path(), no_model);  // last: the folder is whole
  out_folder.commit();
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  printReconstructionSummary(a.scan.folder, scan, rec, reconstruction_s, total, ev ? &*ev : nullptr);
  if (traits) {
    printTraits(*traits);
    const std::filesystem::path truth_traits = scan.groundtruth_dir / "traits.json";
    if (!scan.groundtruth_dir.empty() && std::filesystem::exists(truth_traits)) printTraitErrors(*traits, readTraitsJson(truth_traits));
  } else {
    std::printf("traits           not measured: %s\n", no_traits.c_str());
  }
  std::string files = "trajectory.log";
  if (!rec.cloud.empty()) files += ", cloud.ply";
  if (!rec.mesh.triangles.empty()) files += ", mesh.ply, mesh.glb";
  if (traits) files += ", traits.json, organs.ply";
  files += ", report.json, report.html";
  if (!rec.mesh.triangles.empty()) files += ", model.png";
  std::printf("wrote %s/{%s, complete.json}\n", a.output.c_str(), files.c_str());
  if (no_model) throw NoResultError(a.output + ": " + *no_model);
}

struct EvaluateArgs {
  std::string output, truth;
};

void runEvaluate(const EvaluateArgs& a) {
  const std::filesystem::path out = a.output, gt = a.truth;
  const auto est = readRedwoodLog(out / "trajectory.log");
  const auto truth = readRedwoodLog(gt / "trajectory.log");
  if (est.empty()) throw InputError((out / "trajectory.log").string() + ": no poses to evaluate");
  if (est.size() != truth.size())
    throw InputError((out / "trajectory.log").string() + ": " + std::to_string(est.size()) + " poses, but the truth has " +
                             std::to_string(truth.size()));
  std::vector<bool> registered(est.size(), true);
  nlohmann::json report;
  if (std::filesystem::exists(out / "report.json")) {
    try {
      report = nlohmann::json::parse(readFileBytes(out / "report.json"));
      for (int v : report.value("unregistered_views", std::vector<int>{})) {
        if (v < 0 || size_t(v) >= registered.size())
          throw InputError("unregistered_views names view " + std::to_string(v) + " of " + std::to_string(registered.size()));
        registered[size_t(v)] = false;
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError((out / "report.json").string() + ": " + e.what());
    } catch (const std::runtime_error& e) {
      throw InputError((out / "report.json").string() + ": " + e.what());
    }
  }
  std::optional<TriangleMesh> mesh;
  std::optional<PointCloud> cloud;
  if (std::filesystem::exists(out / "mesh.ply")) mesh = readPlyMesh(out / "mesh.ply");
  if (std::filesystem::exists(out / "cloud.ply")) cloud = readPlyCloud(out / "cloud.ply");
  const std::optional<TriangleMesh> gt_mesh = truthMesh(gt);
  if (!gt_mesh) mesh.reset(), cloud.reset();
  const TriangleMesh none;
  const auto ev = evaluateReconstruction(est, truth, registered, mesh ? &*mesh : nullptr, cloud ? &*cloud : nullptr,
                                         gt_mesh ? *gt_mesh : none);
  printEvaluation(ev);
  nlohmann::json evaluation = evaluationJson(ev);
  // The ceiling (fusion on the true poses) only reconstruct computes: keep what it wrote.
  if (report.contains("evaluation") && report["evaluation"].is_object())
    for (const auto& [key, value] : report["evaluation"].items())
      if (key.rfind("ceiling", 0) == 0 && !evaluation.contains(key)) evaluation[key] = value;
  report["evaluation"] = evaluation;
  writeFileAtomic(out / "report.json", report.dump(2) + "\n");
}

}  // namespace

void addReconstructCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("reconstruct", "register all views of a scan, solve the pose graph, fuse the plant model");
  static ReconstructArgs a;
  a.scan.addTo(cmd);
  cmd->add_option("-o,--output", a.output, "output folder")->required();
  cmd->add_option("--method", a.method, "pairwise registration: gnc-icp, paper, icp")->capture_default_str()->check(CLI::IsMember({"gnc-icp", "paper", "icp"}));
  cmd->add_option("--voxel", a.voxel, "registration feature voxel, m")->capture_default_str()->check(finiteIn(0.002, FlagBounds::kMaxVoxel));
  cmd->add_option("--fine-voxel", a.fine_voxel, "finest ICP voxel, m")->capture_default_str()->check(finiteIn(FlagBounds::kMinVoxel, FlagBounds::kMaxVoxel));
  cmd->add_option("--tsdf-voxel", a.tsdf_voxel, "TSDF voxel, m")->capture_default_str()->check(finiteIn(0.001, 0.05));
  cmd->add_option("--truncation", a.truncation, "TSDF truncation, m")->capture_default_str()->check(finiteIn(0.002, 0.5));
  cmd->add_option("--max-depth", a.max_depth, "depth beyond this is background: neither registered on nor fused, m")->capture_default_str()->check(finiteIn(0.2, FlagBounds::kMaxDepth));
  cmd->add_option("--seed", a.seed, "random seed")->capture_default_str();
  cmd->add_flag("--static-background", a.static_background,
                "fixed camera (turntable): remove what stays in place (default: when scan.json says rig turntable)");
  cmd->add_flag("--no-isolate", a.no_isolate,
                "keep everything in range, not only the object the cameras are aimed at (the plant and its pot)");
  cmd->add_flag("--keep-plane", a.keep_plane, "keep the floor in the fused model (rooms: the floor is part of the scene); it is still found and left out of registration");
  cmd->add_option("--crop", a.crop,
                  "keep only the model inside the box xmin,ymin,zmin,xmax,ymax,zmax (m; for what the isolation misses), in --crop-frame");
  cmd->add_option("--crop-frame", a.crop_frame,
                  "the crop box's frame: model (the plant frame, z up from the floor under the plant) or first-view (the model's first camera: x right, y down, z forward)")
      ->capture_default_str()
      ->check(CLI::IsMember({"model", "first-view"}));
  cmd->add_option("--depth-smoothing", a.depth_smoothing,
                  depthSmoothingHelp(" before registration, its range this many times the frame's measured noise (0 = off)"))
      ->capture_default_str()
      ->check(finiteIn(0, 10));
  cmd->add_option("--mesh-min-views", a.mesh_min_views, "mesh only where at least this many views saw the surface")
      ->capture_default_str()
      ->check(CLI::Range(1, 255));
  cmd->add_option("--decimate", a.decimate, "fewer mesh triangles: merge vertices within cells of this size, m (0.004 keeps about 15 %; 0 = all)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](const std::string& s) {
            const double v = std::strtod(s.c_str(), nullptr);
            return v == 0 || (v >= 0.004 && v <= 0.05) ? std::string() : "must be 0 (off) or a cell of 0.004-0.05 m, not " + s;
          },
          "0 or 0.004-0.05"));
  cmd->add_flag("--no-axis-restore", a.no_axis_restore,
                "turntable: do not bring back the static pixels about the turntable axis (pot, stalk base) for fusion");
  cmd->add_flag("--no-floor", a.no_floor,
                "do not hold the cameras to one common floor plane in the pose graph (the floor is not flat, or moves)");
  cmd->add_flag("--no-ceiling", a.no_ceiling, "skip the fusion on the true poses (the ceiling) when evaluating");
  cmd->callback([] { runReconstruct(a); });

  auto* ev = app.add_subcommand("evaluate", "errors of a reconstruction against ground truth (also written to report.json)");
  static EvaluateArgs e;
  ev->add_option("OUT", e.output, "the output folder of plantrec reconstruct")->required();
  ev->add_option("--truth", e.truth, "the scan's groundtruth/ folder (trajectory.log; mesh.ply or mesh.glb for the model errors)")
      ->required();
  ev->callback([] { runEvaluate(e); });
}

}  // namespace plantrec::cli
