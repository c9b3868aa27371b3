// Measured traits against a simulated plant's true ones (sim/plant_traits.hpp): per trait the
// error, leaves matched to true leaves by insertion height.
#pragma once

#include <optional>
#include <vector>

#include "sim/plant_traits.hpp"
#include "traits/plant_measurement.hpp"

namespace plantrec {

struct LeafMatch {
  int measured = 0, truth = 0;                 // indices
  double length_error = 0, area_error = 0;     // measured − true, m and m²
  double width_error = 0, insertion_error = 0; // m
};

struct TraitError {
  double height_error = 0;                     // measured − true, m
  std::optional<double> stem_diameter_error;   // m, against the internode at the measuring height
  int leaf_count = 0, true_leaf_count = 0;
  double leaf_area_error = 0;                  // m², total
  std::optional<double> projected_area_error;  // m², where the truth knows it
  std::vector<LeafMatch> leaves;               // matched pairs
};

// The true stalk diameter at `height` above the soil: the internode that holds it (the stalk
// starts 2 cm below the soil, sim/plant_generator.cpp); none without internodes.
std::optional<double> trueStemDiameterAt(const PlantTraits& truth, double height);

// Measured leaves matched to true ones: by insertion height and azimuth, under the common height
// offset (±3 cm: where a segmentation puts the insertion) and turn about z (a reconstruction's
// plant frame is the simulation's turned) that match the most leaves; within one offset, pairs
// nearest first, each within `max_insertion_gap` and 30° of it.
std::vector<LeafMatch> matchLeaves(const std::vector<LeafMeasurement>& measured, const std::vector<LeafTraits>& truth,
                                   double max_insertion_gap);

// The errors, leaves matched by matchLeaves.
TraitError compareTraits(const PlantMeasurement& measured, const PlantTraits& truth, double stem_height = 0.05,
                         double max_insertion_gap = 0.06);

}  // namespace plantrec
