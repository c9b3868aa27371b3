#include "capture/point_cloud.hpp"

#include <stdexcept>

namespace plantrec {

PointCloud PointCloud::select(const std::vector<size_t>& indices) const {
  PointCloud out;
  out.points.reserve(indices.size());
  const bool n = hasNormals(), c = hasColors();
  for (size_t i : indices) {
    out.points.push_back(points[i]);
    if (n) out.normals.push_back(normals[i]);
    if (c) out.colors.push_back(colors[i]);
  }
  return out;
}

PointCloud PointCloud::finitePoints() const {
  std::vector<size_t> keep;
  keep.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    if (points[i].allFinite()) keep.push_back(i);
  return select(keep);
}

void PointCloud::transform(const Eigen::Isometry3d& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (auto& p : points) p = Tf * p;
  for (auto& nrm : normals) nrm = Tf.linear() * nrm;
}

void PointCloud::append(const PointCloud& o) {
  if (!empty() && (hasNormals() != o.hasNormals() || hasColors() != o.hasColors()))
    throw std::invalid_argument("PointCloud::append: clouds carry different attributes");
  const bool n = o.hasNormals() && (empty() || hasNormals());
  const bool c = o.hasColors() && (empty() || hasColors());
  points.insert(points.end(), o.points.begin(), o.points.end());
  if (n) normals.insert(normals.end(), o.normals.begin(), o.normals.end());
  if (c) colors.insert(colors.end(), o.colors.begin(), o.colors.end());
  width = height = 0;
}

Eigen::AlignedBox3f PointCloud::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& p : points)
    if (p.allFinite()) box.extend(p);
  return box;
}

}  // namespace plantrec
