#include "capture/surface_model.hpp"

namespace plantrec {

int SurfaceModel::addPart(const std::string& name, TriangleMesh part, const SurfaceMaterial& material) {
  const int id = int(part_names.size());
  part.object_ids.assign(part.triangles.size(), id);
  if (part.normals.size() != part.vertices.size()) part.computeVertexNormals();
  if (mesh.vertices.empty()) mesh = std::move(part);
  else mesh.append(part);
  part_names.push_back(name);
  materials.push_back(material);
  return id;
}

double SurfaceModel::partArea(const std::string& prefix) const {
  double area = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int id = mesh.object_ids.empty() ? 0 : mesh.object_ids[t];
    if (id < 0 || size_t(id) >= part_names.size() || part_names[size_t(id)].rfind(prefix, 0) != 0) continue;
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>(), b = mesh.vertices[tri[1]].cast<double>(),
                          c = mesh.vertices[tri[2]].cast<double>();
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

}  // namespace plantrec
