#include "capture/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace plantrec {

void CameraIntrinsics::validate(const std::string& what) const {
  auto fail = [&](const std::string& why) { throw std::invalid_argument(what + ": " + why); };
  if (width <= 0 || height <= 0 || width > 100000 || height > 100000)
    fail("image size " + std::to_string(width) + "x" + std::to_string(height) + " is not valid");
  for (double v : {fx, fy, cx, cy, distortion.k1, distortion.k2, distortion.p1, distortion.p2,
                   distortion.k3})
    if (!std::isfinite(v)) fail("intrinsics contain a non-finite value");
  if (fx <= 0 || fy <= 0) fail("focal lengths must be positive (fx=" + std::to_string(fx) +
                               ", fy=" + std::to_string(fy) + ")");
  if (cx < -width || cx > 2.0 * width || cy < -height || cy > 2.0 * height)
    fail("principal point lies far outside the image");
  // A focal length of 100 image widths is a field of view of 0.6°: no depth camera; distortion
  // coefficients of real lenses are of order 1.
  if (fx > 100.0 * std::max(width, height) || fy > 100.0 * std::max(width, height))
    fail("focal length " + std::to_string(std::max(fx, fy)) + " px is impossible for a " + std::to_string(width) + "x" +
         std::to_string(height) + " image");
  for (double k : {distortion.k1, distortion.k2, distortion.p1, distortion.p2, distortion.k3})
    if (std::abs(k) > 100) fail("a distortion coefficient beyond +-100 is impossible");
}

// Brown–Conrady: x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²), y likewise.
Eigen::Vector2d CameraIntrinsics::distort(const Eigen::Vector2d& xy) const {
  const auto& d = distortion;
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x),
          y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y};
}

Eigen::Vector2d CameraIntrinsics::undistort(const Eigen::Vector2d& xy_d) const {
  if (distortion.isZero()) return xy_d;
  // Newton iterations on f(x) = distort(x) - x_d with a numeric Jacobian: robust where the
  // fixed-point scheme oscillates (strong negative k2 at the image corners).
  Eigen::Vector2d x = xy_d;
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d f = distort(x) - xy_d;
    if (f.squaredNorm() < 1e-24) break;
    constexpr double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distort(x + Eigen::Vector2d(h, 0)) - distort(x)) / h;
    J.col(1) = (distort(x + Eigen::Vector2d(0, h)) - distort(x)) / h;
    x -= J.inverse() * f;
  }
  return x;
}

std::optional<Eigen::Vector2d> CameraIntrinsics::project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::nullopt;
  const Eigen::Vector2d xd = distort(p.head<2>() / p.z());
  return Eigen::Vector2d(fx * xd.x() + cx, fy * xd.y() + cy);
}

Eigen::Vector3d CameraIntrinsics::rayThrough(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d x = undistort({(uv.x() - cx) / fx, (uv.y() - cy) / fy});
  return {x.x(), x.y(), 1.0};
}

Eigen::Vector3d CameraIntrinsics::unproject(const Eigen::Vector2d& uv, double z) const {
  return rayThrough(uv) * z;
}

CameraIntrinsics kinectV2DepthIntrinsics() {
  CameraIntrinsics c;
  c.width = 512;
  c.height = 424;
  c.fx = 366.7;
  c.fy = 366.0;
  c.cx = 254.0;
  c.cy = 206.0;
  c.distortion = {0.10, -0.29, 0.0, 0.0, 0.11};
  return c;
}

CameraIntrinsics kinectV2ColorIntrinsics() {
  CameraIntrinsics c;
  c.width = 1920;
  c.height = 1080;
  c.fx = 1063.0;
  c.fy = 1062.0;
  c.cx = 950.0;
  c.cy = 522.0;
  return c;
}

Eigen::Isometry3d kinectV2T_color_depth() {
  // The colour camera sits 52 mm beside the depth camera: a depth-frame point p maps to
  // p + t in the colour frame, t = (-52.0, -0.2, +0.3) mm, rotation under 0.1° (taken as 0).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(-0.0520, -0.0002, 0.0003);
  return T;
}

}  // namespace plantrec
