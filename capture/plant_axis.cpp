#include "capture/plant_axis.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "capture/median.hpp"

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
// The width across: between these quantiles (edge noise and flying pixels lie outside).
constexpr double kWidthLow = 0.05, kWidthHigh = 0.95;
}  // namespace

std::optional<Eigen::Vector3d> plantAxisPoint(const PointCloud& plant, const Eigen::Vector4d& floor) {
  const Eigen::Vector3d up = floor.head<3>().normalized();
  // Horizontal axes: `along` the camera's optical axis laid flat, `across` it.
  const Eigen::Vector3d optical(0, 0, 1);
  Eigen::Vector3d along = optical - optical.dot(up) * up;
  if (along.norm() < 1e-6 || plant.size() < kMinPlantBasePoints) return std::nullopt;  // looking straight down
  along.normalize();
  const Eigen::Vector3d across = up.cross(along);
  std::vector<double> height, all_a, all_c;  // every point's height and horizontal coordinates
  for (const auto& pf : plant.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    height.push_back(up.dot(p) + floor[3]), all_a.push_back(along.dot(p)), all_c.push_back(across.dot(p));
  }
  const double bottom = quantile(height, kBottomQuantile);
  const Eigen::Vector2d centre(upperMedian(all_a), upperMedian(all_c));
  std::vector<double> a, c;
  for (size_t i = 0; i < plant.size(); ++i)
    if (height[i] <= bottom + kPlantBaseBand && (Eigen::Vector2d(all_a[i], all_c[i]) - centre).norm() < kBaseRadius)
      a.push_back(all_a[i]), c.push_back(all_c[i]);
  if (a.size() < kMinPlantBasePoints) return std::nullopt;
  const double width = quantile(c, kWidthHigh) - quantile(c, kWidthLow);
  const double at_along = upperMedian(a) + std::sqrt(3.0) / 4 * width, at_across = upperMedian(c);
  // On the floor: the point of the plane n·x + d = 0 with these horizontal coordinates.
  return at_along * along + at_across * across - floor[3] * up;
}

}  // namespace plantrec
