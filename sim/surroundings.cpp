#include "sim/surroundings.hpp"

#include <cmath>
#include <stdexcept>

#include "sim/plant_geometry.hpp"
#include "capture/random.hpp"

namespace plantrec {

Surroundings surroundingsFromName(const std::string& n) {
  if (n == "none") return Surroundings::None;
  if (n == "floor") return Surroundings::Floor;
  if (n == "room") return Surroundings::Room;
  if (n == "clutter") return Surroundings::Clutter;
  throw std::invalid_argument("unknown scene '" + n + "' (known: none, floor, room, clutter)");
}

TriangleMesh makeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(float(i & 1 ? hi.x() : lo.x()), float(i & 2 ? hi.y() : lo.y()), float(i & 4 ? hi.z() : lo.z()));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) m.triangles.emplace_back(f[0], f[1], f[2]), m.triangles.emplace_back(f[0], f[2], f[3]);
  return m;
}

TriangleMesh makeTurntableDisc(double radius, double z_top, double thickness) {
  TriangleMesh side = tubeAlong({{0, 0, z_top - thickness}, {0, 0, z_top}}, {radius, radius}, 64);
  TriangleMesh top;
  top.vertices.emplace_back(0.f, 0.f, float(z_top));
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * M_PI * k / 64;
    top.vertices.emplace_back(float(radius * std::cos(a)), float(radius * std::sin(a)), float(z_top));
  }
  for (int k = 0; k < 64; ++k) top.triangles.emplace_back(0, 1 + k, 1 + (k + 1) % 64);
  side.append(top);
  side.computeVertexNormals();
  return side;
}

namespace {

// A large quad as two triangles; corners in order around it.
TriangleMesh quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  TriangleMesh m;
  for (const auto& p : {a, b, c, d}) m.vertices.push_back(p.cast<float>());
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

}  // namespace

SurfaceModel makeSurroundings(Surroundings kind, double fz, uint64_t seed) {
  SurfaceModel s;
  if (kind == Surroundings::None) return s;
  s.addPart("floor", quad({-6, -6, fz}, {6, -6, fz}, {6, 6, fz}, {-6, 6, fz}), {{0.35f, 0.33f, 0.30f}, 0.5f});
  if (kind == Surroundings::Floor) return s;
  const double wall = 3.0, top = fz + 2.8;
  s.addPart("wall_north", quad({-wall, wall, fz}, {wall, wall, fz}, {wall, wall, top}, {-wall, wall, top}), {{0.8f, 0.8f, 0.75f}, 0.7f});
  s.addPart("wall_west", quad({-wall, -wall, fz}, {-wall, wall, fz}, {-wall, wall, top}, {-wall, -wall, top}), {{0.75f, 0.78f, 0.8f}, 0.7f});
  if (kind == Surroundings::Room) return s;
  // Clutter: a table behind the plant and boxes around it, out of the orbit's path (r 0.45-0.9).
  SeededRng rng(seed ^ 0xc1077u);
  s.addPart("table", makeBox({-1.9, 1.2, fz + 0.72}, {-0.9, 2.0, fz + 0.76}), {{0.45f, 0.3f, 0.18f}, 0.55f});
  for (int i = 0; i < 6; ++i) {
    const double az = 2 * M_PI * (i + rng.uniform(0.2, 0.8)) / 6, r = rng.uniform(0.45, 0.9);
    const double sx = rng.uniform(0.08, 0.25), sy = rng.uniform(0.08, 0.25), sz = rng.uniform(0.05, 0.35);
    const Eigen::Vector3d c(r * std::cos(az), r * std::sin(az), fz);
    s.addPart("box_" + std::to_string(i), makeBox(c - Eigen::Vector3d(sx, sy, 0) / 2, c + Eigen::Vector3d(sx / 2, sy / 2, sz)),
              {{float(rng.uniform(0.2, 0.9)), float(rng.uniform(0.2, 0.9)), float(rng.uniform(0.2, 0.9))}, float(rng.uniform(0.3, 0.8))});
  }
  return s;
}

}  // namespace plantrec
