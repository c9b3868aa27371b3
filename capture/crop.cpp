#include "capture/preprocess.hpp"
#include "capture/triangle_mesh.hpp"

namespace plantrec {

PointCloud cropBox(const PointCloud& cloud, const Eigen::AlignedBox3f& box,
                   const Eigen::Isometry3d& T_box_cloud) {
  const Eigen::Isometry3f T = T_box_cloud.cast<float>();
  std::vector<size_t> keep;
  keep.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points[i].allFinite() && box.contains(T * cloud.points[i])) keep.push_back(i);
  return cloud.select(keep);
}

TriangleMesh cropBox(const TriangleMesh& mesh, const Eigen::AlignedBox3f& box, const Eigen::Isometry3d& T_box_mesh) {
  const Eigen::Isometry3f T = T_box_mesh.cast<float>();
  std::vector<int> index(mesh.vertices.size(), -1);  // old vertex -> new, -1: outside or unused
  std::vector<char> inside(mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) inside[v] = box.contains(T * mesh.vertices[v]);
  TriangleMesh out;
  auto keepVertex = [&](int v) {
    if (index[size_t(v)] < 0) {
      index[size_t(v)] = int(out.vertices.size());
      out.vertices.push_back(mesh.vertices[size_t(v)]);
      if (mesh.normals.size() == mesh.vertices.size()) out.normals.push_back(mesh.normals[size_t(v)]);
      if (mesh.colors.size() == mesh.vertices.size()) out.colors.push_back(mesh.colors[size_t(v)]);
    }
    return index[size_t(v)];
  };
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (!inside[size_t(tri[0])] || !inside[size_t(tri[1])] || !inside[size_t(tri[2])]) continue;
    out.triangles.emplace_back(keepVertex(tri[0]), keepVertex(tri[1]), keepVertex(tri[2]));
    if (mesh.object_ids.size() == mesh.triangles.size()) out.object_ids.push_back(mesh.object_ids[t]);
  }
  return out;
}

}  // namespace plantrec
