#include "capture/surface_model.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

namespace plantrec {

Eigen::Affine3d toMetresZUp(const std::string& up, const std::string& units) {
  double scale = 0;
  if (units == "m") scale = 1;
  else if (units == "cm") scale = 0.01;
  else if (units == "mm") scale = 0.001;
  else throw std::invalid_argument("unknown length unit '" + units + "' (known: m, cm, mm)");
  const bool negative = up.size() == 2 && up[0] == '-';
  const std::string axis = negative ? up.substr(1) : up;
  Eigen::Vector3d from;
  if (axis == "x") from = Eigen::Vector3d::UnitX();
  else if (axis == "y") from = Eigen::Vector3d::UnitY();
  else if (axis == "z") from = Eigen::Vector3d::UnitZ();
  else throw std::invalid_argument("unknown up axis '" + up + "' (known: x, y, z, -x, -y, -z)");
  if (negative) from = -from;
  // The rotation taking the file's up to +Z (a half turn about x for -z).
  const Eigen::Matrix3d R = from.isApprox(-Eigen::Vector3d::UnitZ())
                                ? Eigen::Matrix3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                                : Eigen::Quaterniond::FromTwoVectors(from, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() = scale * R;
  return T;
}

void transformModel(SurfaceModel& model, const Eigen::Affine3d& T) {
  const Eigen::Matrix3f A = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  for (auto& v : model.mesh.vertices) v = A * v + t;
  const Eigen::Matrix3f N = T.linear().inverse().transpose().cast<float>();
  for (auto& n : model.mesh.normals) n = (N * n).normalized();
}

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
