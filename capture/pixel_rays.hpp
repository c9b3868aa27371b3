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

// The depth z (m) of a pixel whose reading z_read lies `range_offset` m short along its ray
// (Scan::range_offset): the point moves by range_offset · ray/|ray|, so z = z_read + range_offset/|ray|
// (|ray| ≥ 1: the ray's z is 1). Without an offset the reading itself, to the bit.
template <typename T>
T rangeCorrectedDepth(T z_read, const Eigen::Matrix<T, 3, 1>& ray, T range_offset) {
  return range_offset == 0 ? z_read : z_read + range_offset / ray.norm();
}

}  // namespace plantrec
