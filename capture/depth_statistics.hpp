// Statistics of raw depth frames that tell a real Kinect v2 recording from a clean simulation
// (the realism issue's definitions, used by `plantrec stats`, the benchmark and the sensor fit):
//  - valid share: valid pixels over all pixels;
//  - local noise: 7x7 windows on a grid of step 7 px, no invalid pixel in them, a plane
//    a + b·u + c·v fitted by least squares, windows with a residual over 25 mm skipped (an
//    edge inside); a window's noise is std(residual)·√(49/46) (3 of 49 degrees of freedom
//    spent on the plane); the median per band of the window's mean depth;
//  - discontinuity pixel: valid, ≥ 2 valid 4-neighbours whose max − min exceeds 100 mm;
//    "between" (flying): its depth more than 30 mm inside that range;
//  - isolated pixel: valid, no valid 4-neighbour (outside the image counts as invalid).
// Frames are pooled: windows and pixels of all frames count together.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace plantrec {

// The depth bands of the local noise, metres: [lo, hi).
struct DepthBand {
  double lo, hi;
  const char* key;  // "0.8-1.5" as in the JSON output
};
constexpr std::array<DepthBand, 4> kNoiseBands{{{0.8, 1.5, "0.8-1.5"}, {1.5, 2.0, "1.5-2.0"},
                                                {2.0, 2.5, "2.0-2.5"}, {2.5, 3.5, "2.5-3.5"}}};

struct DepthStatisticsDefinition {
  int window = 7;                   // px, square; also the grid step
  double max_window_residual = 25;  // mm
  double discontinuity_jump = 100;  // mm between the valid 4-neighbours
  double between_margin = 30;       // mm inside the neighbours' range
};

struct DepthStatistics {
  size_t frames = 0;
  double valid_share = 0;          // of all pixels
  double discontinuity_share = 0;  // of valid pixels
  double flying_share = 0;         // of discontinuity pixels
  double isolated_share = 0;       // of valid pixels
  std::array<std::optional<double>, kNoiseBands.size()> local_noise_mm;  // median per band, nullopt: no window
  std::array<size_t, kNoiseBands.size()> noise_windows{};
};

// As `plantrec stats --json` writes it: valid_share, local_noise_mm {"0.8-1.5": mm or null, …},
// local_noise_windows, discontinuity_share, flying_share, isolated_share, frames.
std::string depthStatisticsToJson(const DepthStatistics& statistics);
// Reads that object (also ../shared/data/kinect-v2-greenhouse/stats.json, which has more keys);
// throws std::runtime_error naming the file and the missing or malformed key.
DepthStatistics readDepthStatisticsJson(const std::string& path);

// Pools frames into one set of statistics; each frame is CV_16UC1 with `depth_scale` units
// per metre (1000: millimetres), 0 = invalid.
class DepthStatisticsAccumulator {
 public:
  explicit DepthStatisticsAccumulator(DepthStatisticsDefinition definition = {}) : def_(definition) {}
  // Throws std::invalid_argument for a frame that is not CV_16UC1 or a scale that is not positive.
  void add(const cv::Mat& depth, double depth_scale = 1000);
  DepthStatistics result() const;

 private:
  DepthStatisticsDefinition def_;
  size_t frames_ = 0, pixels_ = 0, valid_ = 0, discontinuity_ = 0, between_ = 0, isolated_ = 0;
  std::array<std::vector<double>, kNoiseBands.size()> window_noise_;
};

DepthStatistics computeDepthStatistics(const cv::Mat& depth, double depth_scale = 1000);

// The local noise of one frame in metres (the same windows and fit as above): the median over
// the windows whose mean depth lies in [lo_m, hi_m); empty with fewer than `min_windows` there.
std::optional<double> localDepthNoise(const cv::Mat& depth, double depth_scale, double lo_m, double hi_m, size_t min_windows,
                                      const DepthStatisticsDefinition& definition = {});

}  // namespace plantrec
