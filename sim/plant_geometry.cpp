#include "sim/plant_geometry.hpp"

#include <cmath>
#include <stdexcept>

namespace plantrec {

TriangleMesh tubeAlong(const std::vector<Eigen::Vector3d>& axis, const std::vector<double>& radius, int sides) {
  if (axis.size() < 2 || axis.size() != radius.size() || sides < 3)
    throw std::invalid_argument("tubeAlong: needs at least two axis points, one radius each, three sides");
  TriangleMesh m;
  auto tangentAt = [&](size_t i) {
    const Eigen::Vector3d d = axis[std::min(i + 1, axis.size() - 1)] - axis[i == 0 ? 0 : i - 1];
    return d.normalized();
  };
  Eigen::Vector3d t = tangentAt(0);
  Eigen::Vector3d u = t.unitOrthogonal();
  for (size_t i = 0; i < axis.size(); ++i) {
    const Eigen::Vector3d ti = tangentAt(i);
    // Parallel transport: rotate the frame by the rotation taking t to ti.
    u = Eigen::Quaterniond::FromTwoVectors(t, ti) * u;
    u = (u - u.dot(ti) * ti).normalized();
    t = ti;
    const Eigen::Vector3d w = t.cross(u);
    for (int k = 0; k < sides; ++k) {
      const double a = 2 * M_PI * k / sides;
      const Eigen::Vector3d dir = std::cos(a) * u + std::sin(a) * w;
      m.vertices.push_back((axis[i] + radius[i] * dir).cast<float>());
      m.normals.push_back(dir.cast<float>());
    }
  }
  for (size_t i = 0; i + 1 < axis.size(); ++i)
    for (int k = 0; k < sides; ++k) {
      const int a = int(i) * sides + k, b = int(i) * sides + (k + 1) % sides;
      const int c = a + sides, d = b + sides;
      // Counter-clockwise seen from outside.
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c);
    }
  return m;
}

TriangleMesh foldedBlade(const std::vector<BladeSection>& sections, int across_segments, double fold) {
  if (sections.size() < 2 || across_segments < 2 || across_segments % 2)
    throw std::invalid_argument("foldedBlade: needs two sections and an even number of across segments");
  TriangleMesh m;
  const int cols = across_segments + 1;
  for (const auto& s : sections) {
    for (int j = 0; j < cols; ++j) {
      const double t = -1.0 + 2.0 * j / across_segments;  // -1 .. 1 across
      const double half = 0.5 * s.width;
      const Eigen::Vector3d p =
          s.centre + half * (t * std::cos(fold) * s.across + std::abs(t) * std::sin(fold) * s.normal);
      m.vertices.push_back(p.cast<float>());
    }
  }
  for (size_t i = 0; i + 1 < sections.size(); ++i)
    for (int j = 0; j < across_segments; ++j) {
      const int a = int(i) * cols + j, b = a + 1, c = a + cols, d = c + 1;
      m.triangles.emplace_back(a, c, b);
      m.triangles.emplace_back(b, c, d);
    }
  // Drop triangles that collapsed where the width reaches zero (the tip).
  std::vector<Eigen::Vector3i> kept;
  for (const auto& tri : m.triangles) {
    const Eigen::Vector3f e1 = m.vertices[tri[1]] - m.vertices[tri[0]], e2 = m.vertices[tri[2]] - m.vertices[tri[0]];
    if (e1.cross(e2).squaredNorm() > 1e-18f) kept.push_back(tri);
  }
  m.triangles = kept;
  m.computeVertexNormals();
  return m;
}

double ribbonArea(const std::vector<double>& s, const std::vector<double>& width) {
  double a = 0;
  for (size_t i = 0; i + 1 < s.size(); ++i) a += 0.5 * (width[i] + width[i + 1]) * (s[i + 1] - s[i]);
  return a;
}

}  // namespace plantrec
