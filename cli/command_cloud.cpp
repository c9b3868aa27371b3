// plantrec cloud SCAN --frame I -o x.ply: the preprocessed cloud of one frame.
#include <cmath>
#include <iostream>

#include "capture/ply_io.hpp"
#include "capture/view_preprocessing.hpp"
#include "cli/commands.hpp"
#include "fuse/reconstruction.hpp"

namespace plantrec::cli {
namespace {

// The frame smoothed as plantrec reconstruct smooths it (frames noisier than
// ViewPreprocessingOptions::depth_smoothing_min_noise): what is shown
// is what is registered.
ViewPreprocessingOptions withReconstructionSmoothing() {
  ViewPreprocessingOptions o;
  o.depth_smoothing_in_sigmas = ReconstructionOptions{}.preprocessing.depth_smoothing_in_sigmas;
  return o;
}

struct CloudArgs {
  ScanArgument scan;
  int frame = 0;
  std::string output;
  double min_depth = -1, max_depth = -1;
  std::string crop;
  bool keep_flying = false, keep_outliers = false, world = false;
  ViewPreprocessingOptions o = withReconstructionSmoothing();
};

void runCloud(CloudArgs& a) {
  refuseOutputOverInput(a.output, a.scan.folder);
  const Scan scan = a.scan.open();
  if (a.frame < 0 || size_t(a.frame) >= scan.frames.size())
    throw InputError(a.scan.folder + ": --frame " + std::to_string(a.frame) + " does not exist (" +
                             std::to_string(scan.frames.size()) + " frames)");
  const Frame frame = loadFrame(scan, size_t(a.frame));
  ViewPreprocessingOptions o = a.o;
  if (a.min_depth >= 0) o.min_depth = a.min_depth;
  if (a.max_depth >= 0) o.max_depth = a.max_depth;
  if (!a.crop.empty()) {
    const auto v = parseNumberList(a.crop, 6, "--crop");
    o.crop = Eigen::AlignedBox3f(Eigen::Vector3d(v[0], v[1], v[2]).cast<float>(), Eigen::Vector3d(v[3], v[4], v[5]).cast<float>());
  }
  o.remove_flying_pixels = !a.keep_flying;
  o.remove_outliers = !a.keep_outliers;
  ViewPreprocessingReport report;
  PointCloud cloud = preprocessView(frame, scan, o, &report);
  if (report.depth_noise) {
    const bool on = o.depth_smoothing_in_sigmas > 0, smoothed = on && *report.depth_noise >= o.depth_smoothing_min_noise;
    const auto mm = [](double m) { return double(std::lround(10000 * m)) / 10.0; };
    std::cerr << "  depth noise " << mm(*report.depth_noise) << " mm: ";
    if (smoothed) std::cerr << "smoothed (--depth-smoothing)\n";
    else if (on) std::cerr << "not smoothed (calmer than " << mm(o.depth_smoothing_min_noise) << " mm)\n";
    else std::cerr << "not smoothed\n";
  }
  for (const auto& s : report.stages) std::cerr << "  " << s.stage << ": " << s.points_after << " points\n";
  if (cloud.empty())
    throw InputError(a.scan.folder + ": frame " + std::to_string(a.frame) +
                             " has no points left after preprocessing (check the depth range and crop)");
  if (a.world) {
    const auto& ff = scan.frames[size_t(a.frame)];
    const auto T = ff.T_world_cam_known ? ff.T_world_cam_known : ff.T_world_cam_truth;
    if (!T) throw InputError(a.scan.folder + ": --world needs a known or ground-truth pose for the frame");
    cloud.transform(*T);
  }
  writePlyCloud(a.output, cloud, a.world ? "the scan's world (known or true poses)" : "frame " + std::to_string(a.frame) + "'s camera (x right, y down, z forward)");
  std::cout << "wrote " << a.output << ": " << cloud.size() << " points"
            << (cloud.hasColors() ? ", colour" : "") << (cloud.hasNormals() ? ", normals" : "") << "\n";
}

}  // namespace

void addCloudCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("cloud", "export the preprocessed point cloud of one frame as binary PLY");
  static CloudArgs a;
  a.scan.addTo(cmd);
  cmd->add_option("--frame", a.frame, "frame index (0-based)")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("-o,--output", a.output, "output .ply")->required();
  cmd->add_option("--min-depth", a.min_depth, "near limit in metres (default: the sensor's)")->check(finiteIn(0, FlagBounds::kMaxDepth));
  cmd->add_option("--max-depth", a.max_depth, "far limit in metres (default: the sensor's)")->check(finiteIn(0.01, FlagBounds::kMaxDepth));
  cmd->add_option("--crop", a.crop, "keep points in the camera-frame box xmin,ymin,zmin,xmax,ymax,zmax (m)");
  cmd->add_flag("--keep-flying-pixels", a.keep_flying, "skip the flying-pixel (depth edge) filter");
  cmd->add_option("--flying-jump", a.o.flying.max_jump, "depth jump to a neighbour that marks a flying pixel (m)")
      ->capture_default_str()->check(finiteIn(0.001, 1.0));
  cmd->add_option("--depth-smoothing", a.o.depth_smoothing_in_sigmas,
                  depthSmoothingHelp(", its range this many times the frame's measured noise (0 = off; as reconstruct)"))
      ->capture_default_str()
      ->check(finiteIn(0, 10));
  cmd->add_flag("--remove-plane", a.o.remove_plane, "remove the dominant plane (floor, table)");
  cmd->add_option("--plane-distance", a.o.plane_distance, "plane inlier distance (m)")->capture_default_str()->check(finiteIn(0.001, 0.5));
  cmd->add_flag("--central-cluster", a.o.keep_central_cluster, "keep only the cluster nearest the centre");
  cmd->add_flag("--isolate-plant", a.o.isolate_plant, "keep only the object the camera is aimed at (as reconstruct does)");
  cmd->add_option("--cluster-tolerance", a.o.cluster_tolerance, "cluster gap (m)")->capture_default_str()->check(finiteIn(0.001, 1.0));
  cmd->add_option("--voxel", a.o.voxel_size, "voxel size for downsampling (m, 0 = off)")->capture_default_str()->check(zeroOrFiniteIn(FlagBounds::kMinVoxel, 1.0));
  cmd->add_flag("--keep-outliers", a.keep_outliers, "skip statistical outlier removal");
  cmd->add_option("--sor-k", a.o.outlier_k, "neighbours for outlier removal")->capture_default_str()->check(CLI::Range(1, 500));
  cmd->add_option("--sor-alpha", a.o.outlier_alpha, "keep mean kNN distance within mu + alpha sigma")
      ->capture_default_str()->check(finiteIn(0.01, 100));
  cmd->add_option("--normal-radius", a.o.normal_radius, "normal estimation radius (m, 0 = no normals)")
      ->capture_default_str()->check(zeroOrFiniteIn(0.001, 1.0));
  cmd->add_flag("--world", a.world, "write in world coordinates (needs a known or ground-truth pose)");
  cmd->callback([] { runCloud(a); });
}

}  // namespace plantrec::cli
