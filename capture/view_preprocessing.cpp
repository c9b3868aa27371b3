#include "capture/view_preprocessing.hpp"

#include <opencv2/imgproc.hpp>

#include "capture/depth_smoothing.hpp"
#include "capture/parallel_for.hpp"

namespace plantrec {

PointCloud preprocessView(const Frame& frame, const Scan& scan, const ViewPreprocessingOptions& o,
                          ViewPreprocessingReport* report, std::optional<double> recorded_noise) {
  auto note = [&](const char* stage, const PointCloud& c) {
    if (report) report->stages.push_back({stage, c.size()});
  };
  Frame f = frame;
  if (o.remove_flying_pixels) f.depth = removeFlyingPixels(frame.depth, frame.depth_scale, o.flying);
  DepthToCloudOptions d;
  d.min_depth = o.min_depth.value_or(scan.min_depth);
  d.max_depth = o.max_depth.value_or(scan.max_depth);
  if (o.depth_smoothing_in_sigmas > 0 || report) {
    const std::optional<double> noise =
        recorded_noise ? recorded_noise : frameDepthNoise(frame.depth, frame.depth_scale, d.min_depth, d.max_depth);
    if (noise && *noise > 0 && *noise >= o.depth_smoothing_min_noise && o.depth_smoothing_in_sigmas > 0)
      f.depth = smoothDepth(f.depth, frame.depth_scale, o.depth_smoothing_in_sigmas * *noise);
    if (report) report->depth_noise = noise;
  }
  PointCloud cloud = depthToCloud(f, scan, d);
  note("depth to cloud", cloud);
  if (o.crop) cloud = cropBox(cloud, *o.crop), note("crop box", cloud);
  if (o.remove_plane) {
    PlaneRemovalResult plane = removeDominantPlane(cloud, o.plane_distance);
    cloud = std::move(plane.remaining);
    note("plane removal", cloud);
    if (plane.plane && report) {  // unit normal towards the camera (the origin): n·0 + d > 0
      report->up = plane.plane->head<3>();
      report->floor = *plane.plane;
      report->floor_sigma = plane.residual_sigma;
    }
  }
  if (o.keep_central_cluster) cloud = keepCentralCluster(cloud, o.cluster_tolerance), note("central cluster", cloud);
  if (o.voxel_size > 0) cloud = voxelDownsample(cloud, o.voxel_size), note("voxel grid", cloud);
  if (o.remove_outliers) cloud = removeStatisticalOutliers(cloud, o.outlier_k, o.outlier_alpha), note("outlier removal", cloud);
  const bool surroundings = o.isolate_plant && o.keep_surroundings && report;
  if (surroundings && o.normal_radius > 0) estimateNormals(cloud, o.normal_radius, Eigen::Vector3f::Zero());
  if (surroundings) report->surroundings = cloud;
  if (o.isolate_plant) cloud = keepAimedCluster(cloud, o.isolation_gap, o.isolation_merge_gap), note("aimed-at object", cloud);
  if (!surroundings && o.normal_radius > 0) estimateNormals(cloud, o.normal_radius, Eigen::Vector3f::Zero());
  return cloud;
}

cv::Mat keptDepth(const Frame& f, const PointCloud& cloud, const CameraIntrinsics& K) {
  cv::Mat mask = cv::Mat::zeros(f.depth.size(), CV_8U);
  for (const auto& p : cloud.points) {
    const auto uv = K.project(p.cast<double>());
    if (uv && K.inImage(*uv)) mask.at<uint8_t>(int(std::lround(uv->y())), int(std::lround(uv->x()))) = 255;
  }
  cv::dilate(mask, mask, cv::Mat::ones(3, 3, CV_8U));
  cv::Mat out = cv::Mat::zeros(f.depth.size(), CV_16UC1);
  f.depth.copyTo(out, mask);
  return out;
}

FixedCameraViews preprocessFixedCameraViews(const std::vector<Frame>& frames, const Scan& scan,
                                            const ViewPreprocessingOptions& options, size_t views,
                                            const std::function<void(int, int)>& progress, TurntableAxisSearch axis_search) {
  FixedCameraViews out;
  out.views.resize(std::min(views, frames.size()));
  std::vector<cv::Mat> kept(frames.size()), moving(frames.size());
  // The first pass only decides which pixels stay (floor, range) and where up is. No normals,
  // and no statistical outlier removal: the second pass does both on what moves, and on the
  // whole frame (room, clutter) the outlier test took thin leaves for outliers. Bench fuse,
  // turntable scan: worst view 0.18° / 2.0 mm -> 0.08° / 1.5 mm, cloud F@5mm 0.915 -> 0.945,
  // preprocessing 4.8 -> 1.6 s.
  ViewPreprocessingOptions first_pass = options;
  first_pass.normal_radius = 0;
  first_pass.remove_outliers = false;
  first_pass.isolate_plant = false;  // the static room must stay to be learnt; the second pass isolates
  auto firstPass = [&](size_t i) {
    ViewPreprocessingReport report;
    const bool any = cv::countNonZero(frames[i].depth) > 0;
    const PointCloud first = any ? preprocessView(frames[i], scan, first_pass, &report) : PointCloud{};
    if (i < out.views.size()) out.views[i].up = report.up, out.views[i].floor = report.floor, out.views[i].depth_noise = report.depth_noise;
    kept[i] = keptDepth(frames[i], first, scan.depth_intrinsics);  // floor and far range gone (outliers stay: see first_pass)
    moving[i] = kept[i].clone();
  };
  parallelForEach(frames.size(), firstPass, [&](int done, int total) {
    if (progress) progress(done, total);
  });
  removeStaticBackground(moving, scan.depth_scale);
  ViewPreprocessingOptions second = options;
  second.remove_plane = false;
  auto secondPass = [&](size_t i) {
    Frame f = frames[i];
    f.depth = moving[i];
    // Smoothed as the recorded frame's noise says (the masked frame's own flat windows are few,
    // and not the same from frame to frame).
    out.views[i].cloud = cv::countNonZero(f.depth) ? preprocessView(f, scan, second, nullptr, out.views[i].depth_noise) : PointCloud{};
    out.views[i].kept_depth = kept[i];
    out.views[i].moving_depth = keptDepth(f, out.views[i].cloud, scan.depth_intrinsics);
  };
  parallelForEach(out.views.size(), secondPass, [](int, int) {});
  if (axis_search == TurntableAxisSearch::FromStaticPoints && !frames.empty() && out.views[0].up) {
    Frame still = frames[0];
    still.depth = kept[0].clone();
    still.depth.setTo(0, moving[0] > 0);
    DepthToCloudOptions d;
    d.min_depth = scan.min_depth;
    d.max_depth = options.max_depth.value_or(scan.max_depth);
    out.axis = axisFromStaticPoints(depthToCloud(still, scan, d), out.views[0].cloud, out.views[0].up->cast<double>());
  }
  return out;
}

}  // namespace plantrec
