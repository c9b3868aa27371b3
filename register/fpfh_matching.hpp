// FPFH features (PCL, Rusu 2009) and their correspondences between two clouds.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

using Fpfh = std::array<float, 33>;

// FPFH of `keypoints` (with normals) over the neighbours within `radius` in `surface`
// (with normals); pass the same cloud twice to describe every point.
std::vector<Fpfh> computeFpfh(const PointCloud& keypoints, const PointCloud& surface, double radius);

// Pairs (source index, target index) of nearest features; `mutual` keeps only pairs that are
// each other's nearest; `max_ratio` < 1 applies Lowe's ratio test in the source direction.
std::vector<std::pair<int, int>> matchFeatures(const std::vector<Fpfh>& source, const std::vector<Fpfh>& target,
                                               bool mutual, double max_ratio = 1.0);

}  // namespace plantrec
