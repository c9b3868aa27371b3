// One leaf's traits from its points: the midrib as the longest geodesic path from where the leaf
// leaves the stem over a voxel graph of the points, its length, the widest extent across it, the
// blade's area as width integrated along it, its inclination and azimuth. A broadleaf's petiole
// (the narrow start of the midrib) is measured apart: length and area are the blade's.
#pragma once

#include <Eigen/Core>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct StemLine;

struct LeafMeasurement {
  double length = 0;            // m along the midrib, from the stem's surface (or the petiole's end) to the tip
  double petiole_length = 0;    // m from the stem's surface to where the blade begins (0: none found)
  double max_width = 0;         // m
  double area = 0;              // m², one side
  double inclination_deg = 0;   // of the midrib's first part above the horizontal (90: upright)
  double azimuth_deg = 0;       // of the leaf's direction from the stem, counter-clockwise from x, [0, 360)
  double insertion_height = 0;  // m above the soil reference
  // The unseen part between the stem's surface and the first point, counted in length and area
  // (straight on at the leaf's inclination), and whether the leaf starts beyond the stem's cut.
  double base_length = 0, base_area = 0;
  bool base_beyond_cut = false;
  Eigen::Vector3d insertion = Eigen::Vector3d::Zero(), tip = Eigen::Vector3d::Zero();
};

// `leaf` z up; `stem` the traced stem (its centre line gives where the leaf starts) and
// `stem_cut` (m from that line) what the segmentation took as stem; heights from `reference_z`.
// An empty cloud gives an empty measurement.
LeafMeasurement measureLeaf(const PointCloud& leaf, const StemLine& stem, double stem_cut, double reference_z);

// The unseen base taken as a petiole too thin to be seen (2–3 mm against a ToF pixel's 2.7 mm at
// 1 m): out of the blade's length and area, into the petiole's length.
void takeBaseAsPetiole(LeafMeasurement& leaf);

}  // namespace plantrec
