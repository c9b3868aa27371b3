// One leaf's traits from its points: the midrib as the longest geodesic path from where the leaf
// leaves the stem over a voxel graph of the points, its length, the widest extent across it, the
// blade's area as width integrated along it, its inclination and azimuth.
#pragma once

#include <Eigen/Core>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct StemLine;

struct LeafMeasurement {
  double length = 0;            // m along the midrib, from the stem's surface to the tip
  double max_width = 0;         // m
  double area = 0;              // m², one side
  double inclination_deg = 0;   // of the midrib's first part above the horizontal (90: upright)
  double azimuth_deg = 0;       // of the leaf's direction from the stem, counter-clockwise from x, [0, 360)
  double insertion_height = 0;  // m above the soil reference
  Eigen::Vector3d insertion = Eigen::Vector3d::Zero(), tip = Eigen::Vector3d::Zero();
};

// `leaf` z up; `stem` the traced stem (its centre line gives where the leaf starts); heights
// from `reference_z`. An empty cloud gives an empty measurement.
LeafMeasurement measureLeaf(const PointCloud& leaf, const StemLine& stem, double reference_z);

}  // namespace plantrec
