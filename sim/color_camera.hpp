// The colour camera: one ray per pixel, diffuse shading of the materials under a light at the
// camera and one from above, sRGB output like the Kinect's colour stream.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "capture/camera.hpp"
#include "sim/ray_scene.hpp"

namespace plantrec {

// BGR CV_8UC3 image of K's size seen from T_world_cam (camera frame x right, y down, z forward).
cv::Mat renderColor(const RayScene& scene, const CameraIntrinsics& K, const Eigen::Isometry3d& T_world_cam);

}  // namespace plantrec
