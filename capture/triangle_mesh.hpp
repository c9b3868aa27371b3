// An indexed triangle mesh with optional per-vertex normals and colours.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Eigen::Vector3f> normals;  // per vertex, empty or one per vertex
  std::vector<Rgb> colors;               // per vertex, empty or one per vertex
  std::vector<int> object_ids;           // per triangle, empty or one per triangle

  bool empty() const { return triangles.empty(); }
  double area() const;
  Eigen::AlignedBox3f bounds() const;
  void transform(const Eigen::Isometry3d& T);
  void append(const TriangleMesh& other);
  // Area-weighted vertex normals from the triangles.
  void computeVertexNormals();
  // `count` points spread uniformly over the surface (area-weighted triangle choice, uniform
  // barycentrics), with the triangles' normals; the same for the same seed.
  PointCloud samplePoints(size_t count, uint64_t seed) const;
};

}  // namespace plantrec
