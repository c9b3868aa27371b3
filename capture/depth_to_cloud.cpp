#include "capture/depth_to_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "capture/pixel_rays.hpp"

namespace plantrec {
namespace {

Rgb bgrAt(const cv::Mat& bgr, int u, int v) {
  const cv::Vec3b c = bgr.at<cv::Vec3b>(v, u);
  return {c[2], c[1], c[0]};
}

// Colours points from a colour camera at another position. A z-buffer over cells of about one
// depth pixel's footprint in the colour image holds the nearest colour-frame depth; a point is
// painted only if it is within `tol` of the nearest depth in its 3x3 cell neighbourhood.
void colourFromRawColour(PointCloud& cloud, const cv::Mat& color, const Scan& scan, double tol) {
  const CameraIntrinsics& C = scan.color_intrinsics;
  const Eigen::Isometry3f T_color_depth = scan.T_depth_color.inverse().cast<float>();
  const int cell = std::max(1, int(std::ceil(C.fx / scan.depth_intrinsics.fx)));
  const int gw = C.width / cell + 1, gh = C.height / cell + 1;
  std::vector<float> zbuf(size_t(gw) * gh, std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector3f> uvz(cloud.size(), Eigen::Vector3f::Constant(NAN));
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    const Eigen::Vector3f pc = T_color_depth * cloud.points[i];
    const auto uv = C.project(pc.cast<double>());
    if (!uv || !C.inImage(*uv)) continue;
    uvz[i] = Eigen::Vector3f(float(uv->x()), float(uv->y()), pc.z());
    const int gx = int(std::lround(uv->x())) / cell, gy = int(std::lround(uv->y())) / cell;
    float& z = zbuf[size_t(gy) * gw + gx];
    z = std::min(z, pc.z());
  }
  cloud.colors.assign(cloud.size(), Rgb{0, 0, 0});
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!uvz[i].allFinite()) continue;
    const int u = int(std::lround(uvz[i].x())), v = int(std::lround(uvz[i].y()));
    const int gx = u / cell, gy = v / cell;
    float zmin = std::numeric_limits<float>::infinity();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = gx + dx, y = gy + dy;
        if (x >= 0 && y >= 0 && x < gw && y < gh) zmin = std::min(zmin, zbuf[size_t(y) * gw + x]);
      }
    if (uvz[i].z() <= zmin + tol) cloud.colors[i] = bgrAt(color, u, v);
  }
}

}  // namespace

PointCloud depthToCloud(const Frame& frame, const Scan& scan, const DepthToCloudOptions& opt) {
  const CameraIntrinsics& K = scan.depth_intrinsics;
  if (frame.depth.type() != CV_16UC1 || frame.depth.cols != K.width || frame.depth.rows != K.height)
    throw std::invalid_argument("depthToCloud: frame " + std::to_string(frame.index) +
                                ": depth image does not match the depth intrinsics");
  const auto rays_table = sharedPixelRays(K);
  const std::vector<Eigen::Vector3f>& rays = *rays_table;
  const float range_offset = float(scan.range_offset);
  const bool registered_color = opt.with_color && !frame.color.empty() && scan.color_registered;
  PointCloud cloud;
  std::vector<int> pixel;  // pixel index of each point, for colour lookup
  if (opt.organized) {
    cloud.width = K.width;
    cloud.height = K.height;
    cloud.points.assign(rays.size(), Eigen::Vector3f::Constant(NAN));
  }
  for (int v = 0; v < K.height; ++v) {
    const uint16_t* row = frame.depth.ptr<uint16_t>(v);
    for (int u = 0; u < K.width; ++u) {
      const double z = row[u] / frame.depth_scale;
      if (row[u] == 0 || z < opt.min_depth || z > opt.max_depth) continue;
      const size_t idx = size_t(v) * K.width + u;
      const Eigen::Vector3f p = rays[idx] * rangeCorrectedDepth(float(z), rays[idx], range_offset);
      if (opt.organized) cloud.points[idx] = p;
      else cloud.points.push_back(p), pixel.push_back(int(idx));
    }
  }
  if (registered_color) {
    if (frame.color.size() != frame.depth.size())
      throw std::invalid_argument("depthToCloud: registered colour is not at depth resolution");
    cloud.colors.resize(cloud.size());
    for (size_t i = 0; i < cloud.size(); ++i) {
      const int idx = opt.organized ? int(i) : pixel[i];
      cloud.colors[i] = bgrAt(frame.color, idx % K.width, idx / K.width);
    }
  } else if (opt.with_color && !frame.color.empty()) {
    colourFromRawColour(cloud, frame.color, scan, opt.occlusion_tolerance);
  }
  return cloud;
}

}  // namespace plantrec
