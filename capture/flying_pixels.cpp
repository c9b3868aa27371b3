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
      bool edge = false;
      for (int dv = -1; dv <= 1 && !edge; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int x = u + du, y = v + dv;
          if (x < 0 || y < 0 || x >= depth.cols || y >= depth.rows) continue;
          const uint16_t n = depth.at<uint16_t>(y, x);
          if (n != 0 && std::abs(double(n) - double(d)) > limit) {
            edge = true;
            break;
          }
        }
      if (edge) out.at<uint16_t>(v, u) = 0;
    }
  }
  return out;
}

}  // namespace plantrec
