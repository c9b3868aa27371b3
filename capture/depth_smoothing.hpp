// Edge-preserving smoothing of a depth image before it becomes a cloud, as KinectFusion filters
// the raw depth (Newcombe et al. 2011, eq. 2: a bilateral filter): each pixel becomes the mean of
// its neighbours weighted by image distance and by depth difference, so that a surface's noise
// averages out while a depth edge (neighbours far behind or in front) stays sharp.
#pragma once

#include <opencv2/core.hpp>
#include <optional>

namespace plantrec {

// `depth` CV_16UC1 in units of 1/depth_scale m, 0 = invalid (stays invalid, and never weighs in);
// `range_sigma` m, the depth difference at which a neighbour's weight falls to e^(-1/2).
// Throws std::invalid_argument for another image type or a scale or σ that is not positive.
cv::Mat smoothDepth(const cv::Mat& depth, double depth_scale, double range_sigma);

// A frame's depth noise (m) within [min_depth, max_depth): the median of the local noise of its
// 7x7 windows (capture/depth_statistics.hpp, localDepthNoise) with residuals up to 60 mm — not
// the realism statistic's 25 mm, which at 10 mm of noise drops most windows and keeps the calm
// ones (daylight preset, noise scale 3 -> 6, windows about the plant: 8.4 -> 10.4 mm with that
// cap, 8.9 -> 12.1 mm with this one).
// Empty where fewer than 8 windows are flat enough to say.
std::optional<double> frameDepthNoise(const cv::Mat& depth, double depth_scale, double min_depth, double max_depth);

}  // namespace plantrec
