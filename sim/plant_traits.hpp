// The true traits of a generated plant, written beside it as traits.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "capture/surface_model.hpp"

namespace plantrec {

struct LeafTraits {
  double length = 0;  // along the midrib, m
  double width = 0;   // widest, across the (unfolded) blade, m
  double area = 0;    // one side of the blade, m²
  double insertion_height = 0;  // m above the soil
  double azimuth_deg = 0;       // the direction it leaves the stem in, counter-clockwise from x, [0, 360)
  double inclination_deg = 0;   // of the blade's first part above the horizontal
};

struct PlantTraits {
  std::string species;
  uint64_t seed = 0;
  double height = 0;  // highest point above the soil, m
  std::vector<double> stalk_diameter;    // per internode, at its middle, m
  std::vector<double> internode_length;  // m
  std::vector<LeafTraits> leaves;
  double projected_area = 0;  // the plant (not pot, not soil) seen from above, m² (topViewArea)
  double totalLeafArea() const;
};

// The area the plant's parts cover seen from straight above: the union of their triangles
// projected onto the ground, rasterised at cell centres `cell` apart (a cell counts when its
// centre is inside: unbiased at the edges). Parts named pot* and soil* are not the plant.
double topViewArea(const SurfaceModel& model, double cell = 0.001);

void writeTraitsJson(const std::filesystem::path& path, const PlantTraits& traits);
PlantTraits readTraitsJson(const std::filesystem::path& path);

}  // namespace plantrec
