#include "capture/plant_axis.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "capture/median.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {
namespace {
// A pot's wall or a stem's base: the lowest 10 cm of the plant's points; their lowest 2 % set the
// base's bottom (floor speckle and a stray point below it do not).
constexpr double kPlantBaseBand = 0.10;  // m
constexpr double kBottomQuantile = 0.02;
constexpr size_t kMinPlantBasePoints = 30;
// Only base points within this horizontal distance of the whole plant's median position count:
// an object the isolation merged with the plant (a box beside the pot, clutter: 0.15 m apart)
// stands at the plant's side, not at its centre.
constexpr double kBaseRadius = 0.2;  // m
// Base points this close join one object (the per-view isolation's gap, ViewPreprocessingOptions).
constexpr double kBaseClusterGap = 0.05;  // m
// The width across: between these quantiles (edge noise and flying pixels lie outside).
constexpr double kWidthLow = 0.05, kWidthHigh = 0.95;

// Every point's height above the floor and horizontal coordinates (along, across the view).
struct LevelledPoints {
  std::vector<double> height, along, across;
};

// The points of the base band (below `top`) within kBaseRadius of `centre`, horizontally.
std::vector<size_t> baseNear(const LevelledPoints& l, double top, const Eigen::Vector2d& centre) {
  std::vector<size_t> base;
  for (size_t i = 0; i < l.height.size(); ++i)
    if (l.height[i] <= top && (Eigen::Vector2d(l.along[i], l.across[i]) - centre).norm() < kBaseRadius) base.push_back(i);
  return base;
}

// Where the whole plant's median leaves the base out (leaves arching towards the camera pull it
// 35 cm forward: a sugarcane in clutter, measured), the centre of the base band's largest
// cluster instead; empty when it has none of kMinPlantBasePoints.
std::optional<Eigen::Vector2d> largestBaseClusterCentre(const PointCloud& plant, const LevelledPoints& l, double top) {
  PointCloud band;
  std::vector<size_t> index;
  for (size_t i = 0; i < plant.size(); ++i)
    if (l.height[i] <= top) band.points.push_back(plant.points[i]), index.push_back(i);
  const auto clusters = voxelClusters(band, kBaseClusterGap, int(kMinPlantBasePoints));
  const auto largest = std::max_element(clusters.begin(), clusters.end(), [](const auto& x, const auto& y) { return x.size() < y.size(); });
  if (largest == clusters.end()) return std::nullopt;
  std::vector<double> a, c;
  for (size_t k : *largest) a.push_back(l.along[index[k]]), c.push_back(l.across[index[k]]);
  return Eigen::Vector2d(upperMedian(a), upperMedian(c));
}
}  // namespace

std::optional<Eigen::Vector3d> plantAxisPoint(const PointCloud& plant, const Eigen::Vector4d& floor) {
  const Eigen::Vector3d up = floor.head<3>().normalized();
  // Horizontal axes: `along` the camera's optical axis laid flat, `across` it.
  const Eigen::Vector3d optical(0, 0, 1);
  Eigen::Vector3d along = optical - optical.dot(up) * up;
  if (along.norm() < 1e-6 || plant.size() < kMinPlantBasePoints) return std::nullopt;  // looking straight down
  along.normalize();
  const Eigen::Vector3d across = up.cross(along);
  LevelledPoints l;
  for (const auto& pf : plant.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    l.height.push_back(up.dot(p) + floor[3]), l.along.push_back(along.dot(p)), l.across.push_back(across.dot(p));
  }
  const double top = quantile(l.height, kBottomQuantile) + kPlantBaseBand;
  std::vector<size_t> base = baseNear(l, top, Eigen::Vector2d(upperMedian(l.along), upperMedian(l.across)));
  if (base.size() < kMinPlantBasePoints)
    if (const auto centre = largestBaseClusterCentre(plant, l, top)) base = baseNear(l, top, *centre);
  if (base.size() < kMinPlantBasePoints) return std::nullopt;
  std::vector<double> a, c;
  for (size_t i : base) a.push_back(l.along[i]), c.push_back(l.across[i]);
  const double width = quantile(c, kWidthHigh) - quantile(c, kWidthLow);
  const double at_along = upperMedian(a) + std::sqrt(3.0) / 4 * width, at_across = upperMedian(c);
  // On the floor: the point of the plane n·x + d = 0 with these horizontal coordinates.
  return at_along * along + at_across * across - floor[3] * up;
}

}  // namespace plantrec
