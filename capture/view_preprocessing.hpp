// The preprocessing pipeline of one view: depth frame -> clean cloud with normals, in the
// depth camera's frame. A thin layer over the stages in preprocess.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "capture/depth_to_cloud.hpp"
#include "capture/preprocess.hpp"
#include "capture/turntable_axis.hpp"

namespace plantrec {

struct ViewPreprocessingOptions {
  std::optional<double> min_depth, max_depth;  // metres; default: the scan's sensor range
  std::optional<Eigen::AlignedBox3f> crop;     // camera frame; background removal by range
  bool remove_flying_pixels = true;
  // Edge-preserving (bilateral) smoothing of the depth image before it becomes a cloud
  // (capture/depth_smoothing.hpp), its range σ this many times the frame's measured noise
  // (frameDepthNoise); 0: none.
  double depth_smoothing_in_sigmas = 0;
  // Frames measured calmer than this are not smoothed: below it the fine fit from the truth is
  // within 0.6-1.3 mm unsmoothed (bench noise, indoor and 3x indoor), and smoothing blends leaves
  // a few millimetres apart (bench traits --quick, sorghum at 2x noise, 5.2 mm measured: leaf
  // length error 4.5 -> 19.3 %, leaf count exact 50 -> 0 %). A daylight greenhouse: 6-10 mm.
  double depth_smoothing_min_noise = 0.006;  // m
  FlyingPixelOptions flying;
  bool remove_plane = false;                   // floor/table
  double plane_distance = 0.01;
  bool keep_central_cluster = false;
  double cluster_tolerance = 0.02;
  double voxel_size = 0.0;                     // 0: no downsampling
  bool remove_outliers = true;                 // the paper's statistical outlier removal
  int outlier_k = 50;
  double outlier_alpha = 1.0;
  // The plant alone (after outlier removal): the object the camera is aimed at, clusters with
  // gaps up to `isolation_gap`, merged with those within `isolation_merge_gap` of it
  // (keepAimedCluster): people, poles and benches of a greenhouse go.
  bool isolate_plant = false;
  double isolation_gap = 0.05;                 // m
  double isolation_merge_gap = 0.15;           // m: a pole or person nearer than this stays
  // With isolate_plant: also hand back (ViewPreprocessingReport::surroundings) the whole scene
  // the plant was isolated from, with normals — for registration, where what stands near a
  // small plant pins the turn about its axis that the plant alone barely constrains.
  bool keep_surroundings = false;
  double normal_radius = 0.015;                // 0: no normals
};

struct StageCount {
  std::string stage;
  size_t points_after = 0;
};

struct ViewPreprocessingReport {
  std::vector<StageCount> stages;          // the point count after each stage
  std::optional<Eigen::Vector3f> up;       // the removed plane's normal, facing the camera
  std::optional<Eigen::Vector4f> floor;    // the removed plane, n·x + d = 0 with n = up (d > 0)
  double floor_sigma = 0;                  // m: the noise of the view on it (robust σ of its residuals)
  std::optional<double> depth_noise;       // m: frameDepthNoise of the recorded frame (empty: too few flat windows)
  PointCloud surroundings;                 // keep_surroundings: the scene before isolation, with normals
};

// Runs the stages in this order: flying pixels (on the depth image), depth -> cloud with the
// range limits, crop box, dominant plane, central cluster, voxel grid, outliers, the aimed-at
// object (isolate_plant), normals (before the isolation with keep_surroundings: the plant's
// points keep the normals they have in the scene). `recorded_noise`: the frame's noise measured
// on its recorded depth (frameDepthNoise) where `frame` holds only part of it (a mask of what
// moves): the smoothing follows that, not the noise of what is left; empty: measured here.
PointCloud preprocessView(const Frame& frame, const Scan& scan, const ViewPreprocessingOptions& options,
                          ViewPreprocessingReport* report = nullptr, std::optional<double> recorded_noise = std::nullopt);

// The frame's depth at the pixels whose points survived preprocessing (dilated by a pixel).
cv::Mat keptDepth(const Frame& frame, const PointCloud& cloud, const CameraIntrinsics& K);

struct PreprocessedView {
  PointCloud cloud;
  std::optional<Eigen::Vector3f> up;  // the floor's normal in this camera's frame
  std::optional<Eigen::Vector4f> floor;  // the floor plane (n = up), as ViewPreprocessingReport::floor
  cv::Mat kept_depth;    // preprocessFixedCameraViews: the depth its first pass kept (static parts too)
  cv::Mat moving_depth;  // ... and the depth behind `cloud` (keptDepth of the second pass)
  std::optional<double> depth_noise;  // m: frameDepthNoise of the recorded frame (the first pass's)
};

// Views from a fixed camera (a turntable): each frame preprocessed whole first (the floor's
// normal is its up; floor and far background go), then what stays in place from
// frame to frame goes (removeStaticBackground on the kept pixels), then the rest is
// preprocessed again without plane removal — a plane fitted after the floor is gone would be
// a leaf. The first `views` frames are the views returned; all frames teach the static
// background: with only two, a pixel where one frame sees a leaf and the other the room keeps
// both, and the room's pieces ("ghosts" of the other frame's leaves) pull towards no motion.
// The turntable's axis is looked for in what was static in the first frame
// (axisFromStaticPoints: pot rim, disc edge).
struct FixedCameraViews {
  std::vector<PreprocessedView> views;
  std::optional<TurntableAxis> axis;  // in the (one) camera's frame
};
// `progress(done, total)` after each frame's first pass (the slow part); `find_axis` false
// skips the axis (0.2-0.3 s).
enum class TurntableAxisSearch { FromStaticPoints, Later };  // Later: the caller finds it (from the cameras)
FixedCameraViews preprocessFixedCameraViews(const std::vector<Frame>& frames, const Scan& scan,
                                            const ViewPreprocessingOptions& options, size_t views = SIZE_MAX,
                                            const std::function<void(int, int)>& progress = {},
                                            TurntableAxisSearch axis_search = TurntableAxisSearch::FromStaticPoints);

}  // namespace plantrec
