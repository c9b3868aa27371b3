#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "capture/preprocess.hpp"

namespace plantrec {

cv::Mat removeFlyingPixels(const cv::Mat& depth, double depth_scale, const FlyingPixelOptions& opt) {
  if (depth.type() != CV_16UC1) throw std::invalid_argument("removeFlyingPixels: depth must be CV_16UC1");
  cv::Mat out = depth.clone();
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const uint16_t d = depth.at<uint16_t>(v, u);
      if (d == 0) continue;
      const double z = d / depth_scale;
      const double limit = std::max(opt.max_jump, opt.relative_jump * z) * depth_scale;
      // A mixed pixel lies between two surfaces: a neighbour nearer and one farther by more
      // than the limit. A pixel with a jump on one side only is a real edge (a leaf's rim
      // before the background) and stays; noise alone seldom puts both sides that far off.
      bool nearer = false, farther = false;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int x = u + du, y = v + dv;
          if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
          const uint16_t n = depth.at<uint16_t>(y, x);
          if (n == 0) continue;
          nearer |= double(n) < double(d) - limit;
          farther |= double(n) > double(d) + limit;
        }
      if (nearer && farther) out.at<uint16_t>(v, u) = 0;
    }
  }
  return out;
}

double removeStaticBackground(std::vector<cv::Mat>& depths, double depth_scale, double tolerance) {
  if (depths.size() < 2) return 0.0;
  for (const auto& d : depths)
    if (d.type() != CV_16UC1 || d.size() != depths[0].size())
      throw std::invalid_argument("removeStaticBackground: depth frames must be CV_16UC1 of one size");
  const double tol = tolerance * depth_scale;
  size_t valid = 0, removed = 0;
  std::vector<uint16_t> values;
  for (int v = 0; v < depths[0].rows; ++v)
    for (int u = 0; u < depths[0].cols; ++u) {
      values.clear();
      for (const auto& d : depths)
        if (d.at<uint16_t>(v, u)) values.push_back(d.at<uint16_t>(v, u));
      valid += values.size();
      if (values.size() * 2 < depths.size()) continue;  // mostly empty: nothing static to learn
      std::sort(values.begin(), values.end());
      const double median = values[(values.size() - 1) / 2];
      // Static: at least half the frames (and two) see the same depth here.
      size_t agree = 0;
      for (uint16_t x : values) agree += std::abs(double(x) - median) <= tol;
      if (agree < std::max<size_t>(2, (depths.size() + 1) / 2)) continue;
      for (auto& d : depths) {
        uint16_t& x = d.at<uint16_t>(v, u);
        if (x && std::abs(double(x) - median) <= tol) x = 0, ++removed;
      }
    }
  return valid ? double(removed) / double(valid) : 0.0;
}

}  // namespace plantrec
