#include "capture/depth_smoothing.hpp"

#include <opencv2/imgproc.hpp>
#include <cmath>
#include <stdexcept>

#include "capture/depth_statistics.hpp"

namespace plantrec {
namespace {
// The spatial kernel: 5x5 pixels, σ = 1.5 px (a Kinect v2 pixel is 2-3 mm at a plant 1-1.5 m
// away: the average spans about a centimetre, less than a sugarcane leaf's width).
constexpr int kDiameter = 5;
constexpr double kSpaceSigmaPx = 1.5;
// Invalid pixels are set this far (m) behind the farthest valid one before filtering: no valid
// pixel's range weight reaches them (at 20 range σ, e^-200). Not farther: OpenCV tabulates the
// range weights over the image's span of values.
constexpr double kInvalidBehindInSigmas = 20;
// frameDepthNoise: windows with residuals up to this (below the 100 mm jump of a depth edge),
// and at least this many of them.
constexpr double kNoiseWindowMaxResidual = 60;  // mm
constexpr size_t kMinNoiseWindows = 8;
}  // namespace

std::optional<double> frameDepthNoise(const cv::Mat& depth, double depth_scale, double min_depth, double max_depth) {
  DepthStatisticsDefinition def;
  def.max_window_residual = kNoiseWindowMaxResidual;
  return localDepthNoise(depth, depth_scale, min_depth, max_depth, kMinNoiseWindows, def);
}

cv::Mat smoothDepth(const cv::Mat& depth, double depth_scale, double range_sigma) {
  if (depth.type() != CV_16UC1) throw std::invalid_argument("smoothDepth: depth must be CV_16UC1");
  if (!(depth_scale > 0) || !(range_sigma > 0)) throw std::invalid_argument("smoothDepth: scale and range sigma must be positive");
  cv::Mat m;
  depth.convertTo(m, CV_32F, 1.0 / depth_scale);
  const cv::Mat invalid = depth == 0;
  double lo = 0, hi = 0;
  cv::minMaxLoc(m, &lo, &hi);
  m.setTo(hi + kInvalidBehindInSigmas * range_sigma, invalid);
  cv::Mat smooth;
  cv::bilateralFilter(m, smooth, kDiameter, range_sigma, kSpaceSigmaPx, cv::BORDER_REPLICATE);
  cv::Mat out;
  smooth.convertTo(out, CV_16U, depth_scale);
  out.setTo(0, invalid);
  return out;
}

}  // namespace plantrec
