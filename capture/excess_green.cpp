#include "capture/excess_green.hpp"

namespace plantrec {

double excessGreen(const Rgb& c) {
  const double sum = double(c.r) + double(c.g) + double(c.b);
  if (sum <= 0) return 0;
  return (2.0 * c.g - c.r - c.b) / sum;
}

std::optional<double> greenShare(const PointCloud& cloud, double threshold) {
  if (!cloud.hasColors()) return std::nullopt;
  size_t coloured = 0, green = 0;
  for (const Rgb& c : cloud.colors) {
    if (c.r == 0 && c.g == 0 && c.b == 0) continue;
    ++coloured;
    green += excessGreen(c) > threshold;
  }
  if (coloured == 0) return std::nullopt;
  return double(green) / double(coloured);
}

}  // namespace plantrec
