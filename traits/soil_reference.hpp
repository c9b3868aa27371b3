// The soil reference of a plant model (z up): the soil in its pot, the pot's rim when the soil
// is not seen, or the floor under a plant without a pot — the plane traits measure heights from.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "capture/point_cloud.hpp"

namespace plantrec {

enum class SoilReferenceKind { PotSoil, PotRim, Floor };
const char* soilReferenceName(SoilReferenceKind kind);  // "pot soil", "pot rim", "floor"

struct SoilReference {
  SoilReferenceKind kind = SoilReferenceKind::Floor;
  double z = 0;                               // the reference plane's height, m
  double floor_z = 0;                         // the model's lowest points (the pot's foot or the floor)
  Eigen::Vector2d axis = Eigen::Vector2d::Zero();  // the plant's vertical axis (x, y)
  std::optional<double> pot_radius, pot_rim_z;     // m, when a pot was found
};

// A pot: horizontal slices from the lowest point up whose points lie on a circle about the axis
// (the median of the lowest 10 cm), 4–30 cm in radius, walked up to the last one — the rim. The
// soil: the level of the upward-facing points inside the rim, below it. Throws
// std::invalid_argument for an empty cloud.
SoilReference findSoilReference(const PointCloud& cloud_z_up);

}  // namespace plantrec
