#include "capture/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace plantrec {

double TriangleMesh::area() const {
  double a = 0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[t[1]] - vertices[t[0]]).cast<double>().cross((vertices[t[2]] - vertices[t[0]]).cast<double>()).norm();
  return a;
}

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

void TriangleMesh::transform(const Eigen::Isometry3d& T) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  for (auto& v : vertices) v = Tf * v;
  for (auto& n : normals) n = Tf.linear() * n;
}

void TriangleMesh::append(const TriangleMesh& o) {
  const int base = int(vertices.size());
  const bool had_n = normals.size() == vertices.size() && (!vertices.empty() || !o.normals.empty());
  const bool had_c = colors.size() == vertices.size() && (!vertices.empty() || !o.colors.empty());
  const bool had_id = object_ids.size() == triangles.size() && (!triangles.empty() || !o.object_ids.empty());
  vertices.insert(vertices.end(), o.vertices.begin(), o.vertices.end());
  for (const auto& t : o.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(base));
  auto merge = [](auto& mine, const auto& theirs, bool had, size_t their_count, auto fill) {
    if (!had) return mine.clear();
    if (theirs.size() == their_count) mine.insert(mine.end(), theirs.begin(), theirs.end());
    else mine.insert(mine.end(), their_count, fill);
  };
  merge(normals, o.normals, had_n, o.vertices.size(), Eigen::Vector3f(0, 0, 1));
  merge(colors, o.colors, had_c, o.vertices.size(), Rgb{200, 200, 200});
  merge(object_ids, o.object_ids, had_id, o.triangles.size(), 0);
}

void TriangleMesh::computeVertexNormals() {
  normals.assign(vertices.size(), Eigen::Vector3f::Zero());
  for (const auto& t : triangles) {
    // The cross product's length is twice the area: summing it weights by area.
    const Eigen::Vector3f n = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (auto& n : normals) n = n.squaredNorm() > 0 ? n.normalized() : Eigen::Vector3f(0, 0, 1);
}

}  // namespace plantrec

namespace plantrec {

PointCloud TriangleMesh::samplePoints(size_t count, uint64_t seed) const {
  PointCloud out;
  if (triangles.empty() || count == 0) return out;
  std::vector<double> cumulative(triangles.size());
  double total = 0;
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    total += 0.5 * (vertices[tri[1]] - vertices[tri[0]]).cast<double>().cross((vertices[tri[2]] - vertices[tri[0]]).cast<double>()).norm();
    cumulative[t] = total;
  }
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  out.points.reserve(count);
  out.normals.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const size_t t = size_t(std::lower_bound(cumulative.begin(), cumulative.end(), uniform() * total) - cumulative.begin());
    const auto& tri = triangles[std::min(t, triangles.size() - 1)];
    double a = uniform(), b = uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;  // fold the square onto the triangle
    const Eigen::Vector3f p0 = vertices[tri[0]], e1 = vertices[tri[1]] - p0, e2 = vertices[tri[2]] - p0;
    out.points.push_back(p0 + float(a) * e1 + float(b) * e2);
    const Eigen::Vector3f n = e1.cross(e2);
    out.normals.push_back(n.squaredNorm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ());
  }
  return out;
}

}  // namespace plantrec
