// How green a coloured cloud is: excess green (Woebbecke et al. 1995), the phenotyping standard
// for telling plant from soil and background in colour images — ExG = 2g − r − b on chromatic
// coordinates (r = R / (R + G + B), and so on), near 0 for grey, negative for soil, terracotta
// and blue clothing, 0.3–0.6 for leaves.
#pragma once

#include <optional>

#include "capture/point_cloud.hpp"

namespace plantrec {

// A point is plant-green above this excess green: a fixed line between the simulator's leaves
// (0.3–0.6) and its pot, soil and greenhouse hall (below 0). Segmentation in the literature
// picks one per image (Otsu's method); a model's share only needs the two apart.
constexpr double kPlantExcessGreen = 0.1;

double excessGreen(const Rgb& c);  // 0 for black

// The share of the cloud's points whose excess green exceeds `threshold` (black points, which
// no colour pixel coloured, left out of the count); empty without colours or with none coloured.
std::optional<double> greenShare(const PointCloud& cloud, double threshold = kPlantExcessGreen);

}  // namespace plantrec
