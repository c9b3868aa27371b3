// Per-pixel ray directions of a camera, lens distortion removed once for the whole image.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "capture/camera.hpp"

namespace plantrec {

// Row-major, one per pixel: (x/z, y/z, 1), so that a pixel of depth z is at z * ray.
std::vector<Eigen::Vector3f> pixelRays(const CameraIntrinsics& K);
// The same table, shared from the cache without a copy (per-frame loops: TSDF, depth to cloud).
std::shared_ptr<const std::vector<Eigen::Vector3f>> sharedPixelRays(const CameraIntrinsics& K);

}  // namespace plantrec
