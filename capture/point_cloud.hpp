// The point cloud that flows between the modules: positions, optional normals and colours.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace plantrec {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // empty, or one per point
  std::vector<Rgb> colors;               // empty, or one per point
  // Organized clouds keep one entry per depth pixel (row-major) with NaN for no measurement.
  int width = 0, height = 0;

  size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool hasNormals() const { return !normals.empty() && normals.size() == points.size(); }
  bool hasColors() const { return !colors.empty() && colors.size() == points.size(); }
  bool isOrganized() const { return width > 0 && size_t(width) * size_t(height) == points.size(); }

  // The points at `indices`, with their normals and colours; the result is unorganized.
  PointCloud select(const std::vector<size_t>& indices) const;
  // Drops NaN points (and so the organization).
  PointCloud finitePoints() const;
  // Applies T to points and rotates normals.
  void transform(const Eigen::Isometry3d& T);
  void append(const PointCloud& other);
  Eigen::AlignedBox3f bounds() const;
};

}  // namespace plantrec
