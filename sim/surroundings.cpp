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
  if (n == "greenhouse") return Surroundings::Greenhouse;
  throw std::invalid_argument("unknown scene '" + n + "' (known: none, floor, room, clutter, greenhouse)");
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

// 850 nm reflectivities of greenhouse materials (diffuse, approximate): weathered concrete
// 0.3–0.4 (ASTER/ECOSTRESS spectral library, concrete), galvanised steel 0.5, dark clothing
// 0.3–0.5, wood/aluminium benches 0.4–0.6. Glass above the knee walls transmits the Kinect's
// infrared: rays go out of range, as real greenhouse frames show (a quarter of pixels valid).
constexpr float kConcreteIr = 0.25f, kSteelIr = 0.5f, kClothIr = 0.4f, kBenchIr = 0.45f;

// A vertical box of footprint `size` centred at (x, y), from z0 to z1.
TriangleMesh column(double x, double y, double size, double z0, double z1) {
  return makeBox({x - size / 2, y - size / 2, z0}, {x + size / 2, y + size / 2, z1});
}

// A person-sized obstacle standing at (x, y), facing the origin: legs, torso, arms, head.
TriangleMesh person(double x, double y, double fz) {
  const Eigen::Vector2d to_plant = -Eigen::Vector2d(x, y).normalized(), side(-to_plant.y(), to_plant.x());
  TriangleMesh m;
  auto part = [&](double offset, double w, double z0, double z1) {
    const Eigen::Vector2d c = Eigen::Vector2d(x, y) + offset * side;
    m.append(column(c.x(), c.y(), w, fz + z0, fz + z1));
  };
  part(-0.1, 0.16, 0.0, 0.85), part(0.1, 0.16, 0.0, 0.85);   // legs
  part(0.0, 0.36, 0.85, 1.48);                               // torso
  part(-0.25, 0.1, 0.8, 1.45), part(0.25, 0.1, 0.8, 1.45);   // arms
  part(0.0, 0.2, 1.52, 1.75);                                // head
  return m;
}

// A greenhouse hall around the plant: its walls 2–4.9 m from the plant, so that views from
// 1.1 m see them 3.1–6.0 m ahead, as in the real recording ("walls 3–6 m away", stats.json),
// partly beyond the Kinect's 4.5 m; concrete knee walls under glass, steel poles, a bench and a
// person 2 m from the plant.
void addGreenhouse(SurfaceModel& s, double fz) {
  const double xw0 = -4.9, xw1 = 2.4, yw0 = -2.0, yw1 = 3.5, knee = 0.6;
  TriangleMesh walls = makeBox({xw0 - 0.2, yw1, fz}, {xw1 + 0.2, yw1 + 0.2, fz + knee});
  walls.append(makeBox({xw0 - 0.2, yw0 - 0.2, fz}, {xw1 + 0.2, yw0, fz + knee}));
  walls.append(makeBox({xw0 - 0.2, yw0, fz}, {xw0, yw1, fz + knee}));
  walls.append(makeBox({xw1, yw0, fz}, {xw1 + 0.2, yw1, fz + knee}));
  s.addPart("knee_walls", walls, {{0.6f, 0.6f, 0.58f}, kConcreteIr});
  TriangleMesh poles;
  for (int i = 0; i <= 3; ++i) {
    const double x = xw0 + (xw1 - xw0) * i / 3;
    poles.append(column(x, yw0 + 0.1, 0.08, fz, fz + 3.0));
    poles.append(column(x, yw1 - 0.1, 0.08, fz, fz + 3.0));
  }
  poles.append(column(1.5, -1.3, 0.1, fz, fz + 3.0));
  poles.append(column(-1.7, 1.4, 0.1, fz, fz + 3.0));
  s.addPart("poles", poles, {{0.7f, 0.72f, 0.74f}, kSteelIr});
  TriangleMesh bench = makeBox({-1.2, 1.9, fz + 0.76}, {0.8, 2.7, fz + 0.8});
  for (double x : {-1.15, 0.75})
    for (double y : {1.95, 2.65}) bench.append(column(x, y, 0.05, fz, fz + 0.76));
  s.addPart("bench", bench, {{0.5f, 0.45f, 0.4f}, kBenchIr});
  s.addPart("person", person(1.45, 1.4, fz), {{0.2f, 0.25f, 0.4f}, kClothIr});
}

}  // namespace

SurfaceModel makeSurroundings(Surroundings kind, double fz, uint64_t seed) {
  SurfaceModel s;
  if (kind == Surroundings::None) return s;
  if (kind == Surroundings::Greenhouse) {
    s.addPart("floor", quad({-6, -6, fz}, {6, -6, fz}, {6, 6, fz}, {-6, 6, fz}), {{0.5f, 0.5f, 0.48f}, kConcreteIr});
    addGreenhouse(s, fz);
    return s;
  }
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
