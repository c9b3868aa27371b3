#include "fuse/reconstruction.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "capture/depth_to_cloud.hpp"
#include "capture/pixel_rays.hpp"
#include "capture/preprocess.hpp"
#include "capture/turntable_axis.hpp"
#include "capture/view_preprocessing.hpp"
#include "register/stage_clock.hpp"

namespace plantrec {
namespace {

struct PreparedView {
  Frame frame;            // depth masked to what preprocessing kept (the plant)
  PointCloud cloud;       // camera frame, with normals
  std::optional<Eigen::Vector3d> up;
  cv::Mat raw_depth;      // as recorded, for the free-space test
  cv::Mat with_static;    // turntable: kept depth before the static background went
};

struct PreparedScan {
  std::vector<PreparedView> views;
  bool turntable = false;
};

// Frames, static background (a fixed camera is detected by how much is static), preprocessing.
PreparedScan prepareViews(const Scan& scan, const ReconstructionOptions& o, Reconstruction& rec) {
  const size_t n = scan.frames.size();
  auto progress = [&](const std::string& s, int d, int t) {
    if (o.progress) o.progress(s, d, t);
  };
  PreparedScan ps;
  std::vector<PreparedView>& views = ps.views;
  views.resize(n);
  for (size_t i = 0; i < n; ++i) {
    views[i].frame = loadFrame(scan, i);
    views[i].raw_depth = views[i].frame.depth;
    progress("load", int(i) + 1, int(n));
  }
  auto preprocess = [&](size_t i, const cv::Mat& depth, bool remove_plane) {
    Frame f = views[i].frame;
    f.depth = depth;
    ViewPreprocessingOptions p = o.preprocessing;
    p.max_depth = o.max_depth;
    p.remove_plane = remove_plane;
    ViewPreprocessingReport report;
    views[i].cloud = cv::countNonZero(f.depth) ? preprocessView(f, scan, p, &report) : PointCloud{};
    if (report.up) views[i].up = report.up->cast<double>();
    views[i].frame.depth = keptDepth(f, views[i].cloud, scan.depth_intrinsics);
  };
  for (size_t i = 0; i < n; ++i) {
    preprocess(i, views[i].raw_depth, o.preprocessing.remove_plane);
    progress("preprocess", int(i) + 1, int(n));
  }
  // A fixed camera (turntable): what stays in place from frame to frame (pot, turntable, room)
  // goes; only what moves is registered and fused. (Detecting it from the images is not safe:
  // in an orbit at one height a centred, round pot also looks the same in every frame.)
  ps.turntable = o.static_background.value_or(scan.rig == "turntable");
  {
    std::vector<cv::Mat> kept;
    for (const auto& v : views) kept.push_back(v.frame.depth.clone());
    if (ps.turntable) {
      for (size_t i = 0; i < n; ++i) views[i].with_static = kept[i].clone();
      removeStaticBackground(kept, scan.depth_scale);
      for (size_t i = 0; i < n; ++i) {
        const std::optional<Eigen::Vector3d> up = views[i].up;
        preprocess(i, kept[i], false);
        views[i].up = up;
      }
    }
  }
  size_t with_depth = 0;
  for (size_t i = 0; i < n; ++i) {
    with_depth += !views[i].cloud.empty();
    if (views[i].cloud.empty()) rec.warnings.push_back("view " + std::to_string(i) + " has no points after preprocessing");
  }
  if (with_depth == 0)
    throw std::runtime_error(scan.root.string() + ": no frame has any valid depth within " + std::to_string(o.max_depth) + " m");
  return ps;
}

// Turntable scans lose, with the static background, what is round about the turntable axis
// (pot, stalk base): it looks the same in every frame. Once the views are registered, the axis
// is the normal through the centre of the circle of camera centres (axisFromCameraCentres);
// static pixels within `axis_radius` of it and above the turntable's top come back for the fusion.
void restoreAxisPixels(const Scan& scan, PreparedScan& ps, const std::vector<Eigen::Isometry3d>& T_world_cam,
                       const std::vector<bool>& registered, const ReconstructionOptions& o, Reconstruction& rec) {
  std::vector<Eigen::Vector3d> c;
  for (size_t i = 0; i < T_world_cam.size(); ++i)
    if (registered[i]) c.push_back(T_world_cam[i].translation());
  if (!ps.views[0].up) return;
  const auto axis = axisFromCameraCentres(c, T_world_cam[0].linear() * *ps.views[0].up);
  if (!axis || !(axis->radius > 0.1) || axis->rms > 0.05) {
    rec.warnings.push_back("turntable axis not found from the camera centres: pot and stalk base stay removed");
    return;
  }
  const Eigen::Vector3d axis_point = axis->point, n = axis->direction;
  const double radius = axis->radius;
  const auto rays = pixelRays(scan.depth_intrinsics);
  // Candidates per view; the turntable's top is the lowest 2nd percentile of the static points
  // in the ring just outside `axis_radius`.
  std::vector<std::vector<std::pair<int, double>>> cand(ps.views.size());  // pixel, height
  std::vector<double> ring;
  for (size_t i = 0; i < ps.views.size(); ++i) {
    PreparedView& v = ps.views[i];
    if (!registered[i] || v.with_static.empty()) continue;
    for (int k = 0; k < int(v.with_static.total()); ++k) {
      const uint16_t d = v.with_static.at<uint16_t>(k), now = v.frame.depth.at<uint16_t>(k);
      if (d == 0 || now != 0) continue;
      const Eigen::Vector3d p = T_world_cam[i] * (rays[size_t(k)].cast<double>() * (d / scan.depth_scale)) - axis_point;
      const double h = p.dot(n), r = (p - h * n).norm();
      if (r < o.axis_radius) cand[i].emplace_back(k, h);
      else if (r < o.axis_radius + 0.05) ring.push_back(h);
    }
  }
  double top = -1e9;
  if (ring.size() > 50) {
    std::nth_element(ring.begin(), ring.begin() + long(ring.size() / 50), ring.end());
    top = ring[ring.size() / 50] + 0.01;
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
  rec.warnings.push_back("turntable axis found (camera circle radius " + std::to_string(radius) + " m): " +
                         std::to_string(restored) + " static pixels near it restored for fusion");
}

// TSDF mesh and merged cloud of the registered views.
void fuseViews(const Scan& scan, const std::vector<PreparedView>& views, const ReconstructionOptions& o, Reconstruction& rec,
               StageClock& clock) {
  const size_t n = views.size();
  TsdfVolume volume(o.tsdf);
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
    volume.integrate(views[i].frame.depth, scan.depth_scale, scan.depth_intrinsics, rec.T_world_cam[i], color);
    PointCloud c = views[i].cloud;
    c.transform(rec.T_world_cam[i]);
    merged.append(c);
    if (o.progress) o.progress("fusion", int(i) + 1, int(n));
  }
  rec.mesh = volume.extractMesh(o.mesh_min_views);
  clock.lap("tsdf + mesh");
  // The views' normals face their own cameras; moved with the points they stay outward-facing.
  rec.cloud = removeStatisticalOutliers(voxelDownsample(merged, o.cloud_voxel), 20, 2.0);
  clock.lap("fused cloud");
}

double axisAngleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double c = std::clamp(a.rotation().col(2).dot(b.rotation().col(2)), -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

}  // namespace

Reconstruction reconstructScan(const Scan& scan, const ReconstructionOptions& o, const std::vector<PoseGraphEdge>& extra) {
  const size_t n = scan.frames.size();
  if (n < 2) throw std::runtime_error(scan.root.string() + ": a reconstruction needs at least two frames (the scan has " +
                                      std::to_string(n) + ")");
  Reconstruction rec;
  StageClock clock(rec.times);
  auto progress = [&](const std::string& s, int d, int t) {
    if (o.progress) o.progress(s, d, t);
  };
  // 1. Frames, static background, preprocessing.
  PreparedScan ps = prepareViews(scan, o, rec);
  std::vector<PreparedView>& views = ps.views;
  rec.turntable = ps.turntable;
  clock.lap("load + preprocess");

  auto registerViews = [&](size_t src, size_t tgt, const std::optional<Eigen::Isometry3d>& guess) {
    RegistrationOptions ro = o.registration;
    ro.initial_guess = guess;
    ro.source_up = views[src].up;
    ro.target_up = views[tgt].up;
    ro.target_view = TargetView{scan.depth_intrinsics, views[tgt].raw_depth, scan.depth_scale};
    return registerPair(views[src].cloud, views[tgt].cloud, ro);
  };
  // Ok edges, and edges uncertain only through what noise lowers (fewer coinciding points,
  // noisier normals) while the free-space and overlap checks passed; the pose graph still
  // prunes the wrong ones.
  auto usable = [](const RegistrationResult& r) { return r.verdict == Verdict::Ok || uncertainOnlyThroughNoise(r); };
  auto addEdge = [&](size_t src, size_t tgt, const RegistrationResult& r, bool loop) {
    ReconstructionEdge e;
    e.edge.source = int(src);
    e.edge.target = int(tgt);
    e.edge.T_target_source = r.T_target_source;
    e.edge.information = r.information;
    e.edge.loop_closure = loop;
    e.edge.note = verdictName(r.verdict);
    e.pairwise = r;
    rec.edges.push_back(e);
  };

  // 2. Odometry along the frame order; the previous step is the guess for the next.
  std::vector<Eigen::Isometry3d> T(n, Eigen::Isometry3d::Identity());
  std::optional<Eigen::Isometry3d> step;
  for (size_t i = 1; i < n; ++i) {
    const RegistrationResult r = registerViews(i, i - 1, step);
    if (usable(r)) {
      addEdge(i, i - 1, r, false);
      step = r.T_target_source;
      T[i] = T[i - 1] * r.T_target_source;
    } else {
      T[i] = T[i - 1] * step.value_or(Eigen::Isometry3d::Identity());
      rec.warnings.push_back("odometry " + std::to_string(i) + " -> " + std::to_string(i - 1) + " " +
                             verdictName(r.verdict) + ": " + r.reason);
    }
    progress("odometry", int(i), int(n) - 1);
  }
  clock.lap("odometry");

  // 3. Loop closures between views that look the same way (from the current estimate).
  std::vector<std::pair<size_t, size_t>> candidates;
  for (size_t i = 0; i < n; ++i) {
    std::vector<std::pair<double, size_t>> near;
    for (size_t j = 0; j + 1 < i; ++j) {
      const double a = axisAngleDeg(T[i], T[j]);
      if (a < o.loop_closure_max_angle_deg) near.emplace_back(a, j);
    }
    std::sort(near.begin(), near.end());
    for (size_t k = 0; k < near.size() && int(k) < o.loop_closures_per_view; ++k) candidates.emplace_back(i, near[k].second);
  }
  for (size_t c = 0; c < candidates.size(); ++c) {
    const auto [i, j] = candidates[c];
    const RegistrationResult r = registerViews(i, j, Eigen::Isometry3d(T[j].inverse() * T[i]));
    if (usable(r)) addEdge(i, j, r, true);
    progress("loop closures", int(c) + 1, int(candidates.size()));
  }
  for (const auto& e : extra) {
    ReconstructionEdge re;
    re.edge = e;
    re.injected = true;
    rec.edges.push_back(re);
  }
  clock.lap("loop closures");

  // 4. The pose graph.
  std::vector<PoseGraphEdge> edges;
  for (const auto& e : rec.edges) edges.push_back(e.edge);
  PoseGraphOptions go;
  if (scan.hasKnownPoses()) {
    for (const auto& f : scan.frames) go.priors.push_back(f.T_world_cam_known);
    for (size_t i = 0; i < n; ++i) T[i] = *scan.frames[i].T_world_cam_known;
  }
  const PoseGraphResult g = optimizePoseGraph(T, edges, go);
  rec.T_world_cam = g.T_world_cam;
  rec.components = g.components;
  rec.registered.assign(n, false);
  for (int v : g.components[0]) rec.registered[size_t(v)] = true;
  for (size_t e = 0; e < rec.edges.size(); ++e) rec.edges[e].kept = g.edge_kept[e];
  clock.lap("pose graph");

  // 5. Fusion of the registered views (turntable: with what is round about the axis).
  if (ps.turntable && o.restore_axis) {
    restoreAxisPixels(scan, ps, rec.T_world_cam, rec.registered, o, rec);
    clock.lap("turntable axis");
  }
  fuseViews(scan, views, o, rec, clock);
  return rec;
}

Reconstruction fuseWithPoses(const Scan& scan, const std::vector<Eigen::Isometry3d>& T_world_cam,
                             const ReconstructionOptions& o) {
  if (T_world_cam.size() != scan.frames.size())
    throw std::invalid_argument(scan.root.string() + ": fuseWithPoses needs one pose per frame");
  Reconstruction rec;
  StageClock clock(rec.times);
  PreparedScan ps = prepareViews(scan, o, rec);
  rec.turntable = ps.turntable;
  clock.lap("load + preprocess");
  rec.T_world_cam = T_world_cam;
  rec.registered.assign(T_world_cam.size(), true);
  if (ps.turntable && o.restore_axis) restoreAxisPixels(scan, ps, rec.T_world_cam, rec.registered, o, rec);
  fuseViews(scan, ps.views, o, rec, clock);
  return rec;
}

}  // namespace plantrec
