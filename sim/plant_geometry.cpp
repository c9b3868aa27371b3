#include "sim/plant_geometry.hpp"

#include <Eigen/Geometry>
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

Eigen::Vector3d leafDirection(const LeafShape& L, double x) {
  const double e = L.elevation0 - (L.elevation0 + L.droop) * x * x;
  const double az = L.azimuth + L.drift * x;
  return {std::cos(e) * std::cos(az), std::cos(e) * std::sin(az), std::sin(e)};
}

TriangleMesh makeBlade(const LeafShape& L, int sections, int across) {
  if (!L.width_profile) throw std::invalid_argument("makeBlade: the leaf has no width profile");
  std::vector<BladeSection> secs;
  Eigen::Vector3d c = L.base;
  for (int i = 0; i <= sections; ++i) {
    const double x = double(i) / sections;
    if (i > 0) c += (L.length / sections) * leafDirection(L, (i - 0.5) / sections);
    const Eigen::Vector3d T = leafDirection(L, x);
    const double az = L.azimuth + L.drift * x;
    Eigen::Vector3d b(-std::sin(az), std::cos(az), 0);
    const Eigen::Vector3d n = T.cross(b).normalized();
    b = n.cross(T).normalized();
    const Eigen::AngleAxisd twist(L.twist * x, T);
    secs.push_back({c, twist * b, twist * n, L.width * L.width_profile(x, L.widest)});
  }
  return foldedBlade(secs, across, L.fold);
}

double bladeArea(const LeafShape& L) {
  constexpr int kSamples = 4000;
  std::vector<double> s, w;
  for (int i = 0; i <= kSamples; ++i) {
    s.push_back(L.length * i / kSamples);
    w.push_back(L.width * L.width_profile(double(i) / kSamples, L.widest));
  }
  return ribbonArea(s, w);
}

double azimuthDeg(double radians) {
  const double d = std::fmod(radians * 180 / M_PI, 360.0);
  return d < 0 ? d + 360 : d;
}

}  // namespace plantrec
