// FPFH correspondences between two clouds; and PCL's FPFH estimation, the reference that
// fpfh.hpp's own is measured against (tests, bench register).
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "capture/point_cloud.hpp"
#include "register/fpfh.hpp"

namespace plantrec {

// FPFH of `keypoints` (with normals) over the neighbours within `radius` in `surface`
// (with normals); pass the same cloud twice to describe every point.
std::vector<Fpfh> pclFpfh(const PointCloud& keypoints, const PointCloud& surface, double radius);

// Pairs (source index, target index) of nearest features; Mutual keeps only pairs that are
// each other's nearest; `max_ratio` < 1 applies Lowe's ratio test in the source direction.
enum class FeatureMatching { SourceToTarget, Mutual };
std::vector<std::pair<int, int>> matchFeatures(const std::vector<Fpfh>& source, const std::vector<Fpfh>& target,
                                               FeatureMatching matching, double max_ratio = 1.0);

}  // namespace plantrec
