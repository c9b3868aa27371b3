// Depth frame -> point cloud in the depth camera's frame, coloured from registered colour or
// from raw colour through the depth-to-colour extrinsic with an occlusion test.
#pragma once

#include <limits>

#include "capture/frame.hpp"
#include "capture/point_cloud.hpp"
#include "capture/scan.hpp"

namespace plantrec {

struct DepthToCloudOptions {
  double min_depth = 0.0;  // metres; pixels outside [min_depth, max_depth] are dropped
  double max_depth = std::numeric_limits<double>::infinity();
  bool organized = false;  // keep width x height entries with NaN for missing pixels
  bool with_color = true;  // when the frame has colour
  // A point takes colour only if no other point lies more than this much nearer to the colour
  // camera along the same colour-image ray (occluded colour is not painted on).
  double occlusion_tolerance = 0.02;
};

PointCloud depthToCloud(const Frame& frame, const Scan& scan, const DepthToCloudOptions& options = {});

}  // namespace plantrec
