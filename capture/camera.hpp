// Pinhole camera with Brown–Conrady distortion, and the Kinect v2 presets.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace plantrec {

// Radial (k1, k2, k3) and tangential (p1, p2) coefficients, OpenCV's order and meaning.
struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool isZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

// Intrinsics of one camera; camera frame x right, y down, z forward.
struct CameraIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Distortion distortion;

  // Throws std::invalid_argument with a message naming `what` when the values are impossible
  // (non-positive size or focal length, principal point far outside the image, NaN).
  void validate(const std::string& what) const;

  // Normalised undistorted coordinates (x/z, y/z) -> distorted normalised coordinates.
  Eigen::Vector2d distort(const Eigen::Vector2d& xy) const;
  // Inverse of distort() by fixed-point iteration (converges for Kinect-like lenses).
  Eigen::Vector2d undistort(const Eigen::Vector2d& xy_distorted) const;

  // Camera point -> pixel (u right, v down, pixel centres at integers). Empty when z <= 0.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_cam) const;
  // Pixel and depth along z -> camera point.
  Eigen::Vector3d unproject(const Eigen::Vector2d& uv, double z) const;
  // Pixel -> direction (x/z, y/z, 1) of the ray through it, lens distortion removed.
  Eigen::Vector3d rayThrough(const Eigen::Vector2d& uv) const;

  bool inImage(const Eigen::Vector2d& uv) const {
    return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
  }
};

// Kinect v2 depth camera (512x424), mid-range of the iai_kinect2 calibrations in DESIGN.md.
CameraIntrinsics kinectV2DepthIntrinsics();
// Kinect v2 colour camera (1920x1080).
CameraIntrinsics kinectV2ColorIntrinsics();
// Depth-to-colour extrinsic of a Kinect v2: maps depth-camera points into the colour camera.
Eigen::Isometry3d kinectV2T_color_depth();

}  // namespace plantrec
