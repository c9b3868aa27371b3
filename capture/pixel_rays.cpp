#include "capture/pixel_rays.hpp"

#include <map>
#include <mutex>
#include <tuple>

namespace plantrec {

std::shared_ptr<const std::vector<Eigen::Vector3f>> sharedPixelRays(const CameraIntrinsics& K) {
  // Undistortion is a Newton solve per pixel; cache the table per distinct camera.
  using Key = std::tuple<int, int, double, double, double, double, double, double, double, double, double>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const std::vector<Eigen::Vector3f>>> cache;
  const auto& d = K.distortion;
  const Key key{K.width, K.height, K.fx, K.fy, K.cx, K.cy, d.k1, d.k2, d.p1, d.p2, d.k3};
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  auto rays = std::make_shared<std::vector<Eigen::Vector3f>>(size_t(K.width) * K.height);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u)
      (*rays)[size_t(v) * K.width + u] = K.rayThrough(Eigen::Vector2d(u, v)).cast<float>();
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() > 16) cache.clear();  // callers hold theirs
  cache.emplace(key, rays);
  return rays;
}

std::vector<Eigen::Vector3f> pixelRays(const CameraIntrinsics& K) { return *sharedPixelRays(K); }

}  // namespace plantrec
