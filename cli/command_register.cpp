// plantrec register: align two views (of a scan, or two PLY clouds) and judge the result.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "capture/preprocess.hpp"
#include "capture/trajectory.hpp"
#include "capture/view_preprocessing.hpp"
#include "cli/commands.hpp"
#include "fuse/pair_preparation.hpp"
#include "fuse/reconstruction.hpp"
#include "eval/pose_error.hpp"
#include "register/registration.hpp"

namespace plantrec::cli {
namespace {

struct RegisterArgs {
  std::vector<std::string> inputs;  // SCAN, or A.ply B.ply
  std::vector<int> pair;
  std::string method = "gnc-icp", init, output, intrinsics;
  double range_offset_mm = std::numeric_limits<double>::quiet_NaN();  // NaN: the folder's
  double voxel = RegistrationOptions{}.voxel, fine_voxel = RegistrationOptions{}.fine_voxel,
         max_depth = ReconstructionOptions{}.max_depth;  // defaults from the library
  bool json = false, keep_plane = false, central_cluster = false, isolate_plant = false, static_background = false;
  uint64_t seed = RegistrationOptions{}.seed;
};

Eigen::Isometry3d parseInit(const std::string& text) {
  std::vector<double> v;
  if (std::filesystem::exists(text)) {
    std::ifstream in(text);
    double x;
    while (in >> x) v.push_back(x);
    if (v.size() != 16) throw InputError(text + ": expected 16 numbers (a 4x4 matrix, row by row)");
  } else {
    v = parseNumberList(text, 16, "--init");
  }
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[size_t(i)];
  return rigidFromMatrix(M, "--init");
}

nlohmann::json resultJson(const RegistrationResult& r, const std::optional<PoseError>& err) {
  nlohmann::json j;
  std::vector<double> T, info;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) T.push_back(r.T_target_source.matrix()(a, b));
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) info.push_back(r.information(a, b));
  j["method"] = r.method;
  j["T_target_source"] = T;
  j["verdict"] = verdictName(r.verdict);
  j["reason"] = r.reason;
  j["cause"] = verdictReasonName(r.cause);
  j["inlier_ratio"] = r.inlier_ratio;
  j["overlap"] = r.overlap;
  j["inlier_rmse_mm"] = 1000 * r.inlier_rmse;
  j["normal_agreement"] = r.normal_agreement;
  j["stability"] = r.stability;
  j["turn_sharpness"] = r.turn_sharpness ? nlohmann::json(*r.turn_sharpness) : nlohmann::json();
  j["free_space_violation"] = r.free_space_violation;
  j["inliers"] = r.inliers;
  j["iterations"] = r.iterations;
  j["hypothesis"] = r.hypothesis ? nlohmann::json(hypothesisSourceName(*r.hypothesis)) : nlohmann::json();
  j["information"] = info;
  auto& times = j["times"] = nlohmann::json::object();
  for (const auto& t : r.times) times[t.stage] = t.seconds;
  j["total_seconds"] = r.totalSeconds();
  if (err) j["error"] = {{"rotation_deg", err->rotation_deg}, {"translation_mm", err->translation_mm}};
  return j;
}

// The central cluster of `--central-cluster`: points within 5 cm of each other belong together,
// wider than preprocessing's default 2 cm (the command's value since its first version; not
// re-measured).
constexpr double kCentralClusterTolerance = 0.05;  // m

ViewPreprocessingOptions preprocessingOf(const RegisterArgs& a) {
  ViewPreprocessingOptions p;
  p.max_depth = a.max_depth;
  p.remove_plane = !a.keep_plane;
  p.keep_central_cluster = a.central_cluster;
  p.isolate_plant = a.isolate_plant;
  if (a.isolate_plant) p.voxel_size = ReconstructionOptions{}.preprocessing.voxel_size;
  // A pair's depth is smoothed as the reconstruction smooths it (its noise: each frame's own).
  p.depth_smoothing_in_sigmas = ReconstructionOptions{}.preprocessing.depth_smoothing_in_sigmas;
  p.cluster_tolerance = kCentralClusterTolerance;
  return p;
}

// The two clouds and what is known of them: two PLY files, or two views of a scan.
PreparedPair loadPair(const RegisterArgs& a) {
  if (a.inputs.size() == 2) {
    if (!a.pair.empty()) throw InputError("--pair goes with a scan folder, not with two PLY files");
    PreparedPair p;
    p.source = readPlyCloud(a.inputs[0]);
    p.target = readPlyCloud(a.inputs[1]);
    return p;
  }
  if (a.inputs.size() != 1) throw InputError("give a scan folder with --pair I J, or two PLY files (source first, then target)");
  if (a.pair.size() != 2) throw InputError(a.inputs[0] + ": give the views to align with --pair I J");
  const Scan scan = ScanArgument{a.inputs[0], a.intrinsics, a.range_offset_mm}.open();
  return preparePair(scan, a.pair[0], a.pair[1], preprocessingOf(a),
                     a.static_background ? PairBackground::RemoveStatic : PairBackground::Keep);
}

// With ground truth: how the true pose itself scores — worse than the result's, the score misled;
// better, the search missed it.
void printTruthScore(const RegistrationResult& at_truth) {
  std::printf("at the truth  %s: inlier ratio %.3f (%zu inliers), RMSE %.2f mm, normals agree %.2f, free space %.3f",
              verdictName(at_truth.verdict), at_truth.inlier_ratio, at_truth.inliers, 1000 * at_truth.inlier_rmse,
              at_truth.normal_agreement, at_truth.free_space_violation);
  if (at_truth.turn_sharpness) std::printf(", turn %.2f", *at_truth.turn_sharpness);
  std::printf("\n");
}

void printResult(const RegisterArgs& a, const PreparedPair& pair, const RegistrationResult& r, const std::optional<PoseError>& err) {
  std::printf("method        %s (%zu source points, %zu target points)\n", r.method.c_str(), pair.source.size(), pair.target.size());
  std::printf("T_target_source\n");
  for (int i = 0; i < 4; ++i)
    std::printf("  % .6f % .6f % .6f % .6f\n", r.T_target_source(i, 0), r.T_target_source(i, 1), r.T_target_source(i, 2),
                r.T_target_source(i, 3));
  std::printf("verdict       %s%s%s\n", verdictName(r.verdict), r.reason.empty() ? "" : ": ", r.reason.c_str());
  std::printf("inlier ratio  %.3f of the overlap (%zu inliers), overlap %.3f, RMSE %.2f mm, normals agree %.2f\n",
              r.inlier_ratio, r.inliers, r.overlap, 1000 * r.inlier_rmse, r.normal_agreement);
  if (r.hypothesis) std::printf("refined from  %s\n", hypothesisSourceName(*r.hypothesis));
  if (const auto& axis = pair.inputs.turntable_axis)
    std::printf("turntable     axis through (%.3f, %.3f, %.3f) m, from a circle of radius %.3f m (%zu static points, rms %.1f mm)\n",
                axis->point.x(), axis->point.y(), axis->point.z(), axis->radius, axis->support, 1e3 * axis->rms);
  else if (a.static_background)
    std::printf("turntable     no axis found in the static points (no pot rim or disc edge seen)\n");
  if (r.free_space_violation >= 0) std::printf("free space    %.3f of the moved source seen through by the target camera (of what it does not see edge-on)\n", r.free_space_violation);
  if (r.turn_sharpness)
    std::printf("turn          %.2f of the inliers lost under a %.0f deg turn about the vertical\n", *r.turn_sharpness,
                QualityOptions{}.turn_probe_deg);
  std::printf("time          %.3f s (", r.totalSeconds());
  for (size_t i = 0; i < r.times.size(); ++i) std::printf("%s%s %.3f", i ? ", " : "", r.times[i].stage.c_str(), r.times[i].seconds);
  std::printf(")\n");
  if (err) std::printf("ground truth  rotation error %.3f deg, translation error %.2f mm\n", err->rotation_deg, err->translation_mm);
}

void writeOutputs(const RegisterArgs& a, OutputFolder& out, const PreparedPair& pair, const RegistrationResult& r,
                  const std::optional<PoseError>& err) {
  PointCloud moved = pair.source;
  moved.transform(r.T_target_source);
  const char* frame = "the target's camera (x right, y down, z forward)";
  writePlyCloud(out.path() / "source_aligned.ply", moved, frame);
  writePlyCloud(out.path() / "target.ply", pair.target, frame);
  writeFileAtomic(out.path() / "registration.json", resultJson(r, err).dump(2) + "\n");
  out.commit();
  if (!a.json) std::printf("wrote         %s/{source_aligned,target}.ply, registration.json\n", a.output.c_str());
}

void runRegister(const RegisterArgs& a) {
  for (const auto& in : a.inputs)
    if (!a.output.empty()) refuseOutputOverInput(a.output, in);
  std::optional<OutputFolder> out_folder;
  if (!a.output.empty()) out_folder.emplace(a.output, "registration.json");
  PreparedPair pair = loadPair(a);
  RegistrationOptions o;
  o.method = registrationMethodFromName(a.method);
  o.voxel = a.voxel;
  o.fine_voxel = a.fine_voxel;
  o.seed = a.seed;
  if (!a.init.empty()) pair.inputs.initial_guess = parseInit(a.init);
  const RegistrationResult r = registerPair(pair.source, pair.target, o, pair.inputs);
  std::optional<PoseError> err;
  if (pair.truth) err = poseError(r.T_target_source, *pair.truth);
  if (a.json) {
    std::cout << resultJson(r, err).dump(2) << "\n";
  } else {
    printResult(a, pair, r, err);
    if (pair.truth) printTruthScore(assessPose(pair.source, pair.target, *pair.truth, o, pair.inputs));
  }
  if (out_folder) writeOutputs(a, *out_folder, pair, r, err);
  if (r.verdict == Verdict::Failed) throw NoResultError("registration failed: " + r.reason);
}

}  // namespace

void addRegisterCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("register", "align two views: SCAN --pair I J, or SOURCE.ply TARGET.ply");
  static RegisterArgs a;
  cmd->add_option("inputs", a.inputs, "a scan folder, or two PLY clouds (source first: it is moved onto the target)")
      ->required()->expected(1, 2);
  cmd->add_option("--pair", a.pair, "with a scan: source view I and target view J")->expected(2)->check(CLI::NonNegativeNumber);
  cmd->add_option("--method", a.method, "gnc-icp (default), paper, icp")->capture_default_str()->check(CLI::IsMember({"gnc-icp", "paper", "icp"}));
  cmd->add_option("--init", a.init, "initial guess T_target_source: a file with a 4x4 matrix, or 16 numbers a,b,...");
  cmd->add_option("--voxel", a.voxel, "gnc-icp: feature voxel size, m")->capture_default_str()->check(finiteIn(0.002, FlagBounds::kMaxVoxel));
  cmd->add_option("--fine-voxel", a.fine_voxel, "finest ICP voxel and assessment grid, m")->capture_default_str()->check(finiteIn(FlagBounds::kMinVoxel, FlagBounds::kMaxVoxel));
  cmd->add_option("--max-depth", a.max_depth, "with a scan: drop depth beyond this, m")->capture_default_str()->check(finiteIn(0.1, FlagBounds::kMaxDepth));
  cmd->add_flag("--keep-plane", a.keep_plane, "with a scan: do not remove the dominant plane (floor, table); on it the views can turn and slide unnoticed");
  cmd->add_flag("--isolate-plant", a.isolate_plant, "with a scan: register only the object the camera is aimed at (reconstruct registers on everything within range, floor removed, and fuses only that object)");
  cmd->add_flag("--central-cluster", a.central_cluster, "with a scan: keep only the plant at the centre (clutter, turntable rooms)");
  cmd->add_flag("--static-background", a.static_background,
                "with a scan from a fixed camera (turntable): drop what is the same in both frames");
  cmd->add_option("--intrinsics", a.intrinsics, "fx,fy,cx,cy,width,height for TUM folders");
  addRangeOffsetOption(cmd, a.range_offset_mm);
  cmd->add_option("--seed", a.seed, "random seed")->capture_default_str();
  cmd->add_option("-o,--output", a.output, "folder for the aligned clouds and registration.json");
  cmd->add_flag("--json", a.json, "print the whole result as one JSON object");
  cmd->callback([] { runRegister(a); });
}

}  // namespace plantrec::cli
