#include "sim/color_camera.hpp"

#include <algorithm>
#include <cmath>

#include "capture/color_space.hpp"
#include "capture/pixel_rays.hpp"

namespace plantrec {

cv::Mat renderColor(const RayScene& scene, const CameraIntrinsics& K, const Eigen::Isometry3d& T_world_cam) {
  const auto rays = pixelRays(K);
  const Eigen::Matrix3f R = T_world_cam.rotation().cast<float>();
  const Eigen::Vector3f origin = T_world_cam.translation().cast<float>();
  const Eigen::Vector3f sky(0, 0, 1);
  cv::Mat img(K.height, K.width, CV_8UC3);
#pragma omp parallel
  {
    std::vector<Eigen::Vector3f> dirs(static_cast<size_t>(K.width));
    std::vector<SurfaceHit> hits(static_cast<size_t>(K.width));
#pragma omp for schedule(dynamic, 8)
    for (int v = 0; v < K.height; ++v) {
      for (int u = 0; u < K.width; ++u) dirs[size_t(u)] = R * rays[size_t(v) * K.width + u];
      scene.intersect(origin, dirs.data(), size_t(K.width), 0.05f, 50.f, hits.data());
      auto* row = img.ptr<cv::Vec3b>(v);
      for (int u = 0; u < K.width; ++u) {
        const SurfaceHit& h = hits[size_t(u)];
        Eigen::Vector3f c(0.02f, 0.02f, 0.025f);  // nothing hit: a dark room
        if (h.hit()) {
          const Eigen::Vector3f d = dirs[size_t(u)].normalized();
          const Eigen::Vector3f n = h.normal.dot(d) > 0 ? Eigen::Vector3f(-h.normal) : h.normal;
          // Lambert: ambient + headlight (the camera's own light) + light from above.
          const float shade = 0.25f + 0.55f * std::max(0.f, -n.dot(d)) + 0.3f * std::max(0.f, n.dot(sky));
          c = scene.albedo(h) * shade;
        }
        row[u] = cv::Vec3b(linearToSrgb(c.z()), linearToSrgb(c.y()), linearToSrgb(c.x()));
      }
    }
  }
  return img;
}

}  // namespace plantrec
