// Fast Point Feature Histograms (Rusu, Blodow, Beetz, ICRA 2009), written for gnc-icp's grids:
// one radius search per point over a voxel hash instead of PCL's two kd-tree searches. It follows
// PCL's FPFHEstimation conventions (11 bins per angle, neighbours weighted by 1 / d², each
// sub-histogram summing to 100), so descriptors agree with PCL's (tests/test_register.cpp) and
// the matching thresholds hold for both. Bench register: 5x faster than PCL's on the same clouds.
#pragma once

#include <array>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

using Fpfh = std::array<float, 33>;

// The FPFH of every point of `cloud` (with normals) over its neighbours within `radius`.
// Deterministic whatever the thread count.
std::vector<Fpfh> fpfhFeatures(const PointCloud& cloud, double radius);

}  // namespace plantrec
