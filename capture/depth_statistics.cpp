#include "capture/depth_statistics.hpp"
#include "capture/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "capture/median.hpp"
#include "capture/atomic_file.hpp"

namespace plantrec {
namespace {

// Depth of every pixel in millimetres, 0 = invalid.
std::vector<double> toMillimetres(const cv::Mat& depth, double depth_scale) {
  std::vector<double> mm(depth.total());
  const double k = 1000.0 / depth_scale;
  for (int v = 0; v < depth.rows; ++v) {
    const uint16_t* row = depth.ptr<uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) mm[size_t(v) * size_t(depth.cols) + size_t(u)] = row[u] * k;
  }
  return mm;
}

// The noise of one n x n window at (u0, v0), or a negative value when it does not count.
// On a centred grid the columns 1, u, v of the design matrix are orthogonal, so the least
// squares plane is a = mean, b = Σ u·d / Σ u², c = Σ v·d / Σ v² (normal equations, diagonal).
double windowNoise(const std::vector<double>& mm, int width, int u0, int v0, int n, double max_residual,
                   double* mean_depth) {
  const double h = 0.5 * (n - 1);
  double sum = 0, su = 0, sv = 0, suu = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double d = mm[size_t(v0 + j) * size_t(width) + size_t(u0 + i)];
      if (d <= 0) return -1;
      sum += d, su += (i - h) * d, sv += (j - h) * d, suu += (i - h) * (i - h);
    }
  const double count = double(n) * n, a = sum / count, b = su / suu, c = sv / suu;
  double ssr = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double r = mm[size_t(v0 + j) * size_t(width) + size_t(u0 + i)] - a - b * (i - h) - c * (j - h);
      if (std::abs(r) > max_residual) return -1;
      ssr += r * r;
    }
  *mean_depth = a;
  return std::sqrt(ssr / count) * std::sqrt(count / (count - 3));  // std · √(49/46)
}

// Every window of the grid that counts: f(noise, mean depth), both in millimetres.
template <typename F>
void forEachWindow(const std::vector<double>& mm, int width, int height, const DepthStatisticsDefinition& def, const F& f) {
  const int n = def.window;
  for (int v0 = 0; v0 + n <= height; v0 += n)
    for (int u0 = 0; u0 + n <= width; u0 += n) {
      double mean = 0;
      const double noise = windowNoise(mm, width, u0, v0, n, def.max_window_residual, &mean);
      if (noise >= 0) f(noise, mean);
    }
}

}  // namespace

void DepthStatisticsAccumulator::add(const cv::Mat& depth, double depth_scale) {
  if (depth.type() != CV_16UC1) throw std::invalid_argument("depth statistics need a 16-bit single-channel depth image");
  if (!(depth_scale > 0) || !std::isfinite(depth_scale)) throw std::invalid_argument("depth scale must be positive");
  const int W = depth.cols, H = depth.rows;
  const std::vector<double> mm = toMillimetres(depth, depth_scale);
  auto at = [&](int u, int v) { return u < 0 || v < 0 || u >= W || v >= H ? 0.0 : mm[size_t(v) * size_t(W) + size_t(u)]; };
  ++frames_;
  pixels_ += depth.total();
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const double d = at(u, v);
      if (d <= 0) continue;
      ++valid_;
      const double nb[4] = {at(u - 1, v), at(u + 1, v), at(u, v - 1), at(u, v + 1)};
      int count = 0;
      double lo = 0, hi = 0;
      for (double x : nb) {
        if (x <= 0) continue;
        lo = count ? std::min(lo, x) : x, hi = count ? std::max(hi, x) : x;
        ++count;
      }
      if (count == 0) ++isolated_;
      if (count < 2 || hi - lo <= def_.discontinuity_jump) continue;
      ++discontinuity_;
      if (d > lo + def_.between_margin && d < hi - def_.between_margin) ++between_;
    }
  forEachWindow(mm, W, H, def_, [&](double noise, double mean) {
    for (size_t b = 0; b < kNoiseBands.size(); ++b)
      if (mean >= 1000 * kNoiseBands[b].lo && mean < 1000 * kNoiseBands[b].hi) window_noise_[b].push_back(noise);
  });
}

DepthStatistics DepthStatisticsAccumulator::result() const {
  DepthStatistics s;
  s.frames = frames_;
  auto share = [](size_t a, size_t b) { return b ? double(a) / double(b) : 0.0; };
  s.valid_share = share(valid_, pixels_);
  s.discontinuity_share = share(discontinuity_, valid_);
  s.flying_share = share(between_, discontinuity_);
  s.isolated_share = share(isolated_, valid_);
  for (size_t b = 0; b < kNoiseBands.size(); ++b) {
    s.noise_windows[b] = window_noise_[b].size();
    if (!window_noise_[b].empty()) s.local_noise_mm[b] = median(window_noise_[b]);
  }
  return s;
}

DepthStatistics computeDepthStatistics(const cv::Mat& depth, double depth_scale) {
  DepthStatisticsAccumulator acc;
  acc.add(depth, depth_scale);
  return acc.result();
}

std::optional<double> localDepthNoise(const cv::Mat& depth, double depth_scale, double lo_m, double hi_m, size_t min_windows,
                                      const DepthStatisticsDefinition& def) {
  if (depth.type() != CV_16UC1) throw std::invalid_argument("depth noise needs a 16-bit single-channel depth image");
  if (!(depth_scale > 0) || !std::isfinite(depth_scale)) throw std::invalid_argument("depth scale must be positive");
  std::vector<double> noise;
  forEachWindow(toMillimetres(depth, depth_scale), depth.cols, depth.rows, def, [&](double w, double mean) {
    if (mean >= 1000 * lo_m && mean < 1000 * hi_m) noise.push_back(w);
  });
  if (noise.size() < std::max<size_t>(min_windows, 1)) return std::nullopt;
  return median(noise) / 1000;
}

std::string depthStatisticsToJson(const DepthStatistics& s) {
  nlohmann::json j, noise, windows;
  for (size_t b = 0; b < kNoiseBands.size(); ++b) {
    noise[kNoiseBands[b].key] = s.local_noise_mm[b] ? nlohmann::json(*s.local_noise_mm[b]) : nlohmann::json(nullptr);
    windows[kNoiseBands[b].key] = s.noise_windows[b];
  }
  j["frames"] = s.frames;
  j["valid_share"] = s.valid_share;
  j["local_noise_mm"] = noise;
  j["local_noise_windows"] = windows;
  j["discontinuity_share"] = s.discontinuity_share;
  j["flying_share"] = s.flying_share;
  j["isolated_share"] = s.isolated_share;
  return j.dump(2) + "\n";
}

DepthStatistics readDepthStatisticsJson(const std::string& path) {
  DepthStatistics s;
  const std::string text = readFileBytes(path);  // names the file when it cannot be read
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    auto share = [&](const char* key) {
      const double v = j.at(key).get<double>();
      if (!(v >= 0 && v <= 1)) throw InputError(std::string(key) + " must be a share in [0, 1]");
      return v;
    };
    s.frames = j.value("frames", size_t(0));
    s.valid_share = share("valid_share");
    s.discontinuity_share = share("discontinuity_share");
    s.flying_share = share("flying_share");
    s.isolated_share = share("isolated_share");
    const auto& noise = j.at("local_noise_mm");
    for (size_t b = 0; b < kNoiseBands.size(); ++b) {
      const char* key = kNoiseBands[b].key;
      if (noise.contains(key) && !noise.at(key).is_null()) {
        const double v = noise.at(key).get<double>();
        if (!(v > 0 && v < 1000)) throw InputError(std::string("local_noise_mm.") + key + " must be in (0, 1000) mm");
        s.local_noise_mm[b] = v;
      }
      if (j.contains("local_noise_windows") && j.at("local_noise_windows").contains(key))
        s.noise_windows[b] = j.at("local_noise_windows").at(key).get<size_t>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw InputError(path + ": " + e.what());
  }
  return s;
}

}  // namespace plantrec
