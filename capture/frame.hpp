// One depth frame (and its colour) of a scan.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>

namespace plantrec {

struct Frame {
  int index = 0;
  double timestamp = 0;      // seconds; 0 where the layout has none
  cv::Mat depth;             // CV_16UC1, `depth_scale` units per metre, 0 = no measurement
  double depth_scale = 1000; // 1000 = millimetres (Kinect, Open3D); TUM uses 5000
  cv::Mat color;             // CV_8UC3 BGR, empty when the scan has none
  std::optional<Eigen::Isometry3d> T_world_cam;  // known pose (turntable, tracker), if any

  double depthMetres(int u, int v) const { return depth.at<uint16_t>(v, u) / depth_scale; }
};

}  // namespace plantrec
