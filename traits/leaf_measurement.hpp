// One leaf's traits from its points: the midrib as the longest geodesic path from where the leaf
// leaves the stem over a voxel graph of the points, its length, the widest extent across it, the
// blade's area as width integrated along it, its inclination and azimuth. A broadleaf's petiole
// (the narrow start of the midrib, or its unseen base) is measured apart once the plant is known
// to hold its leaves on petioles (takePetiole): length and area are then the blade's.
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
  // The midrib's start narrower than a quarter of the blade's widest for at least a centimetre
  // (0: none), counted in length and area: a broadleaf's petiole — or, on a grass, the blade's
  // base half hidden where it leaves the stem.
  double narrow_length = 0, narrow_area = 0;
  Eigen::Vector3d insertion = Eigen::Vector3d::Zero(), tip = Eigen::Vector3d::Zero();
};

// `leaf` z up; `stem` the traced stem (its centre line gives where the leaf starts) and
// `stem_cut` (m from that line) what the segmentation took as stem; heights from `reference_z`.
// An empty cloud gives an empty measurement.
LeafMeasurement measureLeaf(const PointCloud& leaf, const StemLine& stem, double stem_cut, double reference_z);

// The length beyond a narrow start (the whole length without one): what tells a leaf from a
// fragment, petiole or not.
double bladeLength(const LeafMeasurement& leaf);

// Whether the leaf looks as if it hangs on a petiole: a narrow start, or a start beyond the stem's cut.
bool looksPetiolate(const LeafMeasurement& leaf);

// The leaf's narrow start and the unseen base before it, or (with no narrow start, the leaf
// starting beyond the stem's cut) its unseen base alone — a petiole too thin to be seen (2–3 mm
// against a ToF pixel's 2.7 mm at 1 m) — out of the blade's length and area, into the petiole's.
void takePetiole(LeafMeasurement& leaf);

}  // namespace plantrec
