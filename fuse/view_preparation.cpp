#include "fuse/view_preparation.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "capture/depth_to_cloud.hpp"
#include "capture/input_error.hpp"
#include "capture/parallel_for.hpp"
#include "fuse/mesh_decimation.hpp"
#include "fuse/plant_frame.hpp"
#include "capture/pixel_rays.hpp"
#include "capture/plant_axis.hpp"
#include "capture/preprocess.hpp"
#include "capture/turntable_axis.hpp"
#include "capture/view_preprocessing.hpp"

namespace plantrec::detail {

namespace {
// A view keeps its surroundings for registration only where they add at least this share to
// the plant's points. Measured: on a bare floor isolation takes only speckle (0-0.2 %), a box
// beside the plant adds 5 % to a view, clutter and greenhouse views 15-235 %.
constexpr double kMinSurroundingsShare = 0.01;

// The turntable axis from the registered camera centres is trusted when their circle is wider
// than this and fits it this well (a camera turned about a point, or centres off any circle,
// give no axis).
constexpr double kMinCameraCircleRadius = 0.1, kMaxCameraCircleRms = 0.05;  // m
// The turntable's top: a low percentile (1/kTopPercentileDivisor) of the static points in a ring
// kTopRingWidth wide just outside axis_radius, raised by kAboveTop; with fewer than
// kMinRingPoints the top is unknown and every candidate comes back.
constexpr double kTopRingWidth = 0.05, kAboveTop = 0.01;  // m
constexpr size_t kTopPercentileDivisor = 50, kMinRingPoints = 50;
// The fused cloud's statistical outlier removal: k = 20, α = 2.0, looser than the paper's per-view
// 50 / 1.0 (ViewPreprocessingOptions) — each view's outliers are gone already; this catches
// the stray points the merged views leave. Set with the first fusion; not tuned since.
constexpr int kFusedOutlierK = 20;
constexpr double kFusedOutlierAlpha = 2.0;

// Frames are independent: each is read, then preprocessed, by one thread.
template <typename Progress>
void loadFrames(const Scan& scan, std::vector<PreparedView>& views, const Progress& progress) {
  parallelForEach(
      views.size(),
      [&](size_t i) {
        views[i].frame = loadFrame(scan, i);
        views[i].raw_depth = views[i].frame.depth;
      },
      [&](int d, int t) { progress("load", d, t); });
}

template <typename Progress>
void preprocessMovingCameraViews(const Scan& scan, const ViewPreprocessingOptions& p, bool with_floor,
                                 std::vector<PreparedView>& views, const Progress& progress) {
  ViewPreprocessingOptions keeping_floor = p;
  keeping_floor.remove_plane = false;
  keeping_floor.keep_surroundings = false;
  auto one = [&](size_t i) {
    ViewPreprocessingReport report;
    Frame& f = views[i].frame;
    views[i].cloud = cv::countNonZero(f.depth) ? preprocessView(f, scan, p, &report) : PointCloud{};
    if (with_floor && !views[i].cloud.empty())
      views[i].with_floor = preprocessView(f, scan, keeping_floor, nullptr, report.depth_noise);
    if (report.up) views[i].up = report.up->cast<double>();
    if (report.floor) views[i].floor = report.floor->cast<double>();
    views[i].noise = report.depth_noise;
    if (views[i].floor && p.isolate_plant) views[i].axis_point = plantAxisPoint(views[i].cloud, *views[i].floor);
    if (double(report.surroundings.size()) > (1 + kMinSurroundingsShare) * double(views[i].cloud.size()))
      views[i].surroundings = std::move(report.surroundings);
    f.depth = keptDepth(f, views[i].cloud, scan.depth_intrinsics);
  };
  parallelForEach(views.size(), one, [&](int d, int t) { progress("preprocess", d, t); });
}

}  // namespace

RegistrationInputs pairInputs(const Scan& scan, const PreparedView& source, const PreparedView& target) {
  RegistrationInputs in;
  in.source_up = source.up, in.target_up = target.up;
  in.source_axis_point = source.axis_point, in.target_axis_point = target.axis_point;
  in.target_view = TargetView{scan.depth_intrinsics, target.raw_depth, scan.depth_scale, scan.range_offset};
  return in;
}

PreparedScan prepareViews(const Scan& scan, const ReconstructionOptions& o, Reconstruction& rec) {
  const size_t n = scan.frames.size();
  auto progress = [&](const std::string& s, int d, int t) {
    if (o.progress) o.progress(s, d, t);
  };
  PreparedScan ps;
  std::vector<PreparedView>& views = ps.views;
  views.resize(n);
  loadFrames(scan, views, progress);
  ViewPreprocessingOptions p = o.preprocessing;
  p.max_depth = o.max_depth;
  // A fixed camera (turntable): what stays in place from frame to frame (pot, turntable, room)
  // goes; only what moves is registered and fused. (Detecting it from the images is not safe:
  // in an orbit at one height a centred, round pot also looks the same in every frame.)
  ps.turntable = o.static_background.value_or(scan.rig == Rig::Turntable);
  if (ps.turntable) {
    std::vector<Frame> frames;
    for (const auto& v : views) frames.push_back(v.frame);
    const FixedCameraViews fixed =
        preprocessFixedCameraViews(frames, scan, p, n, [&](int done, int total) { progress("preprocess", done, total); },
                                   TurntableAxisSearch::Later);  // from the registered cameras
    for (size_t i = 0; i < n; ++i) {
      const PreprocessedView& f = fixed.views[i];
      views[i].cloud = f.cloud;
      if (f.up) views[i].up = f.up->cast<double>();
      if (f.floor) views[i].floor = f.floor->cast<double>();  // for the plant frame only (not the pose graph)
      views[i].with_static = f.kept_depth;
      views[i].frame.depth = f.moving_depth;
      views[i].noise = f.depth_noise;
    }
  } else {
    preprocessMovingCameraViews(scan, p, o.floor_in_model && p.remove_plane, views, progress);
  }
  if (ps.turntable && o.floor_in_model)
    rec.warnings.push_back("the floor is not fused: before a turntable's fixed camera it is static background");
  else if (o.floor_in_model)
    rec.warnings.push_back("the floor is in the model: its traits (height, leaves, hull) are of everything fused, not of the plant alone");
  // The noise of every recorded frame, as its preprocessing measured it (empty: too few flat
  // windows, or no depth), for the report.
  rec.depth_noise.clear();
  for (const auto& v : views) rec.depth_noise.push_back(v.noise);
  size_t with_depth = 0;
  for (size_t i = 0; i < n; ++i) {
    with_depth += !views[i].cloud.empty();
    if (views[i].cloud.empty()) rec.warnings.push_back("view " + std::to_string(i) + " has no points after preprocessing");
  }
  if (with_depth == 0)
    throw InputError(scan.root.string() + ": no frame has any valid depth within " + std::to_string(o.max_depth) + " m");
  return ps;
}

void restoreAxisPixels(const Scan& scan, PreparedScan& ps, const std::vector<Eigen::Isometry3d>& T_world_cam,
                       const std::vector<bool>& registered, const ReconstructionOptions& o, Reconstruction& rec) {
  std::vector<Eigen::Vector3d> c;
  for (size_t i = 0; i < T_world_cam.size(); ++i)
    if (registered[i]) c.push_back(T_world_cam[i].translation());
  if (!ps.views[0].up) return;
  const auto axis = axisFromCameraCentres(c, T_world_cam[0].linear() * *ps.views[0].up);
  if (!axis || !(axis->radius > kMinCameraCircleRadius) || axis->rms > kMaxCameraCircleRms) {
    rec.warnings.push_back("turntable axis not found from the camera centres: pot and stalk base stay removed");
    return;
  }
  const Eigen::Vector3d axis_point = axis->point, n = axis->direction;
  const double radius = axis->radius;
  const auto rays = pixelRays(scan.depth_intrinsics);
  // Candidates per view, and the ring that gives the turntable's top.
  std::vector<std::vector<std::pair<int, double>>> cand(ps.views.size());  // pixel, height
  std::vector<double> ring;
  for (size_t i = 0; i < ps.views.size(); ++i) {
    PreparedView& v = ps.views[i];
    if (!registered[i] || v.with_static.empty()) continue;
    for (int k = 0; k < int(v.with_static.total()); ++k) {
      const uint16_t d = v.with_static.at<uint16_t>(k), now = v.frame.depth.at<uint16_t>(k);
      if (d == 0 || now != 0) continue;
      const Eigen::Vector3d ray = rays[size_t(k)].cast<double>();
      const Eigen::Vector3d p = T_world_cam[i] * (ray * rangeCorrectedDepth(d / scan.depth_scale, ray, scan.range_offset)) - axis_point;
      const double h = p.dot(n), r = (p - h * n).norm();
      if (r < o.axis_radius) cand[i].emplace_back(k, h);
      else if (r < o.axis_radius + kTopRingWidth) ring.push_back(h);
    }
  }
  double top = -1e9;
  if (ring.size() > kMinRingPoints) {
    const size_t k = ring.size() / kTopPercentileDivisor;
    std::nth_element(ring.begin(), ring.begin() + long(k), ring.end());
    top = ring[k] + kAboveTop;
  }
  size_t restored = 0;
  for (size_t i = 0; i < ps.views.size(); ++i) {
    if (cand[i].empty()) continue;
    PreparedView& v = ps.views[i];
    cv::Mat depth = v.frame.depth.clone();
    for (const auto& [k, h] : cand[i])
      if (h > top) depth.at<uint16_t>(k) = v.with_static.at<uint16_t>(k), ++restored;
    Frame f = v.frame;
    f.depth = depth;
    ViewPreprocessingOptions p = o.preprocessing;
    p.max_depth = o.max_depth;
    p.remove_plane = false;
    v.cloud = preprocessView(f, scan, p);
    v.frame.depth = keptDepth(f, v.cloud, scan.depth_intrinsics);
  }
  rec.axis_pixels_restored = restored;
  rec.warnings.push_back("turntable axis found (camera circle radius " + std::to_string(radius) + " m): " +
                         std::to_string(restored) + " static pixels near it restored for fusion");
}

void putFloorsBack(const Scan& scan, PreparedScan& ps) {
  for (PreparedView& v : ps.views) {
    if (v.with_floor.empty()) continue;
    v.cloud = std::move(v.with_floor);
    v.with_floor = PointCloud{};
    Frame f = v.frame;
    f.depth = v.raw_depth;
    v.frame.depth = keptDepth(f, v.cloud, scan.depth_intrinsics);
  }
}

std::vector<PreparedView> isolatedViews(const Scan& scan, const std::vector<PreparedView>& views,
                                        const std::vector<Eigen::Isometry3d>& T, const std::vector<bool>& registered,
                                        const ReconstructionOptions& o, PlantIsolationResult* summary) {
  std::vector<PreparedView> out = views;
  std::vector<std::optional<Eigen::Vector4d>> floors;
  std::vector<const PointCloud*> clouds;
  for (const auto& v : views) floors.push_back(v.floor), clouds.push_back(&v.cloud);
  const auto floor = floorFromViews(T, registered, floors);
  if (!o.preprocessing.isolate_plant || !floor || o.floor_in_model) return out;
  PlantIsolationOptions io = o.isolation;
  io.gap = o.preprocessing.isolation_gap;
  const PlantIsolationResult r = isolatePlantInWorld(clouds, T, registered, floor->up, floor->d, io);
  if (summary) *summary = r;
  if (!r.applied) return out;
  for (size_t i = 0; i < out.size(); ++i) {
    if (!registered[i] || out[i].cloud.empty()) continue;
    std::vector<size_t> kept;
    for (size_t k = 0; k < r.keep[i].size(); ++k)
      if (r.keep[i][k]) kept.push_back(k);
    if (kept.size() == out[i].cloud.size()) continue;
    out[i].cloud = out[i].cloud.select(kept);
    out[i].frame.depth = keptDepth(out[i].frame, out[i].cloud, scan.depth_intrinsics);
  }
  return out;
}

void fuseViews(const Scan& scan, const std::vector<PreparedView>& views, const ReconstructionOptions& o, Reconstruction& rec,
               StageClock& clock) {
  const size_t n = views.size();
  TsdfOptions tsdf = o.tsdf;
  tsdf.max_depth = o.max_depth;  // the reconstruction's one depth limit (ReconstructionOptions::max_depth)
  TsdfVolume volume(tsdf);
  PointCloud merged;
  for (size_t i = 0; i < n; ++i) {
    if (!rec.registered[i] || views[i].cloud.empty()) continue;
    cv::Mat color;
    if (!views[i].frame.color.empty()) {
      if (scan.color_registered) {
        color = views[i].frame.color;
      } else {  // colour per depth pixel through the extrinsic, occlusion-tested
        DepthToCloudOptions d;
        d.organized = true;
        const PointCloud org = depthToCloud(views[i].frame, scan, d);
        color = cv::Mat::zeros(views[i].frame.depth.size(), CV_8UC3);
        if (org.hasColors())
          for (size_t k = 0; k < org.size(); ++k)
            color.at<cv::Vec3b>(int(k) / color.cols, int(k) % color.cols) = cv::Vec3b(org.colors[k].b, org.colors[k].g, org.colors[k].r);
      }
    }
    volume.integrate(views[i].frame.depth, scan.depth_scale, scan.depth_intrinsics, rec.T_world_cam[i], color, scan.range_offset);
    PointCloud c = views[i].cloud;
    c.transform(rec.T_world_cam[i]);
    merged.append(c);
    if (o.progress) o.progress("fusion", int(i) + 1, int(n));
  }
  rec.mesh = volume.extractMesh(o.mesh_min_views);
  rec.coverage = volume.surfaceCoverage();
  if (o.mesh_decimation_cell > 0) rec.mesh = decimateMesh(rec.mesh, o.mesh_decimation_cell);
  clock.lap("tsdf + mesh");
  // The views' normals face their own cameras; moved with the points they stay outward-facing.
  rec.cloud = removeStatisticalOutliers(voxelDownsample(merged, o.cloud_voxel), kFusedOutlierK, kFusedOutlierAlpha);
  clock.lap("fused cloud");
}

}  // namespace plantrec::detail
