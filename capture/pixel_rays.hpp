// Per-pixel ray directions of a camera, lens distortion removed once for the whole image.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "capture/camera.hpp"

namespace plantrec {

// Row-major, one per pixel: (x/z, y/z, 1), so that a pixel of depth z is at z * ray.
std::vector<Eigen::Vector3f> pixelRays(const CameraIntrinsics& K);

}  // namespace plantrec
