// A plant model (z up) split into organs: below the soil reference (pot, soil, floor), the stem
// traced up from the soil as a chain of slice centres, and the leaves — what is left, in
// connected pieces, each split into the leaves it branches into (traits/leaf_split.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "capture/point_cloud.hpp"
#include "traits/leaf_measurement.hpp"
#include "traits/leaf_split.hpp"
#include "traits/soil_reference.hpp"

namespace plantrec {

enum class Organ : uint8_t { Pot, Stem, Leaf, Other };  // Pot: everything at or below the soil reference
const char* organName(Organ organ);                    // "pot", "stem", "leaf", "other"

struct OrganOptions {
  double stem_slice = 0.02;       // m: the stem is traced slice by slice
  double stem_search = 0.04;      // m: a slice's stem points lie this near the centre below it
  // m: the 80th percentile of a slice's points' distance from its centre; wider is where leaves
  // leave the stem (a maize or sugarcane whorl), and the stem ends.
  double stem_max_radius = 0.02;
  double stem_cut_factor = 2.0;   // stem points: within this many stem radii of the centre line
  double min_stem_cut = 0.015;    // m
  double leaf_gap = 0.012;        // m: points this close belong to one leaf (cloud at 2 mm: 6 voxels)
  size_t min_leaf_points = 60;
  double min_leaf_length = 0.04;  // m along the midrib: shorter pieces are "other"
  LeafSplitOptions split;         // a piece of touching leaves told apart (traits/leaf_split.hpp)
};

struct StemLine {
  std::vector<Eigen::Vector3d> centres;  // one per slice from the soil reference up
  double radius = 0;                     // m: the median radius of its slices
  double top_z = 0;                      // m: where the traced stem ends
  // The centre at height z (the nearest slice's; above the top, the top's).
  Eigen::Vector3d at(double z) const;
};

struct OrganLabels {
  std::vector<Organ> organ;  // per point
  std::vector<int> leaf;     // per point: the leaf's index, or -1
  std::vector<LeafMeasurement> leaves;  // per leaf, measured as its piece was told from a fragment
  StemLine stem;
};

OrganLabels segmentOrgans(const PointCloud& cloud_z_up, const SoilReference& reference, const OrganOptions& options = {});

}  // namespace plantrec
