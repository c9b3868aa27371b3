#include "sim/plant_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/plant_geometry.hpp"
#include "capture/random.hpp"

namespace plantrec {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The stalk's axis: a curve of arc length, leaning at the base and bending with constant
// curvature in a random plane. position(s) and direction(s) by integration on a fine grid.
struct StalkAxis {
  std::vector<Eigen::Vector3d> points;  // every `step` metres of arc length
  double step = 0.002;
  Eigen::Vector3d at(double s) const {
    const double f = std::clamp(s / step, 0.0, double(points.size() - 1));
    const size_t i = std::min(size_t(f), points.size() - 2);
    return points[i] + (f - double(i)) * (points[i + 1] - points[i]);
  }
};

StalkAxis makeAxis(double length, double lean, double lean_azimuth, double curvature, double bend_azimuth) {
  StalkAxis a;
  Eigen::Vector3d dir = Eigen::AngleAxisd(lean, Eigen::Vector3d(-std::sin(lean_azimuth), std::cos(lean_azimuth), 0)) *
                        Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d bend_axis(-std::sin(bend_azimuth), std::cos(bend_azimuth), 0);
  Eigen::Vector3d p(0, 0, -0.02);  // starts just below the soil surface
  const int n = int(std::ceil((length + 0.02) / a.step)) + 1;
  for (int i = 0; i < n; ++i) {
    a.points.push_back(p);
    p += a.step * dir;
    dir = (Eigen::AngleAxisd(curvature * a.step, bend_axis) * dir).normalized();
  }
  return a;
}

// Blade width along the length, as a fraction of the widest: 0.55 at the base, 1 at
// `widest`, falling to a point at the tip.
double grassBladeWidth(double x, double widest) {
  if (x < widest) return 0.55 + 0.45 * std::sin(0.5 * M_PI * x / widest);
  return std::pow(std::max(0.0, (1.0 - x) / (1.0 - widest)), 0.7);
}

TriangleMesh disc(double z, double radius, int sides) {
  TriangleMesh m;
  m.vertices.emplace_back(0.f, 0.f, float(z));
  for (int k = 0; k < sides; ++k) {
    const double a = 2 * M_PI * k / sides;
    m.vertices.emplace_back(float(radius * std::cos(a)), float(radius * std::sin(a)), float(z));
  }
  for (int k = 0; k < sides; ++k) m.triangles.emplace_back(0, 1 + k, 1 + (k + 1) % sides);
  m.computeVertexNormals();
  return m;
}

}  // namespace

void addPot(const PlantSpecies& sp, double detail, SurfaceModel& model) {
  if (!sp.pot) return;
  const int pot_sides = std::max(24, int(48 * std::sqrt(detail)));
  model.addPart("pot", tubeAlong({{0, 0, -sp.pot_height}, {0, 0, 0.015}}, {sp.pot_radius_bottom, sp.pot_radius_top}, pot_sides),
                {sp.pot_color, sp.pot_ir});
  model.addPart("soil", disc(0.0, sp.pot_radius_top * 0.995, pot_sides), {{0.06f, 0.04f, 0.025f}, 0.2f});
}

namespace {

// A grass stalk (sugarcane, maize, sorghum): nodes along a curved axis, the radius tapering
// from base to top and swelling at each node.
struct GrassStalk {
  const PlantSpecies& sp;
  std::vector<double> node_s{0.0};  // arc length of each node above the soil (0: the base)
  double length = 0;                // to the tip, above the last node
  StalkAxis axis;

  double radiusAt(double s) const {
    const double f = std::clamp(s / node_s.back(), 0.0, 1.0);
    double r = 0.5 * (sp.stalk_diameter_base + (sp.stalk_diameter_top - sp.stalk_diameter_base) * f);
    double bump = 0;
    for (size_t k = 1; k < node_s.size(); ++k) {
      const double d = (s - node_s[k]) / (0.5 * sp.node_ring_length);
      bump = std::max(bump, std::exp(-d * d));
    }
    r *= 1.0 + (sp.node_swelling - 1.0) * bump;
    if (s > node_s.back()) r *= std::sqrt(std::max(0.0, (length - s) / (length - node_s.back())));
    return r;
  }
};

constexpr double kGrowingTip = 0.03;     // m of stalk above the last node
constexpr double kBelowSoil = 0.02;      // m: the axis starts this far below the soil surface
constexpr double kTopLeafRoom = 0.05;    // m: the sheath length of the top leaf's missing internode

// Internodes: short at the base and top, longest in the middle; then the axis.
GrassStalk growStalk(const PlantSpecies& sp, SeededRng& rng, PlantTraits& tr) {
  GrassStalk st{sp, {0.0}, 0, {}};
  const int n = rng.uniformInt(sp.internodes_min, sp.internodes_max);
  for (int i = 0; i < n; ++i) {
    const double len = sp.internode_length * (0.45 + 0.55 * std::sin(M_PI * (i + 0.5) / n)) * rng.uniform(0.9, 1.1);
    tr.internode_length.push_back(len);
    st.node_s.push_back(st.node_s.back() + len);
  }
  st.length = st.node_s.back() + kGrowingTip;
  st.axis = makeAxis(st.length, rng.uniform(0, sp.lean_max_deg) * kDeg, rng.uniform(0, 2 * M_PI),
                     rng.uniform(0, sp.curvature_max), rng.uniform(0, 2 * M_PI));
  for (int i = 0; i < n; ++i) tr.stalk_diameter.push_back(2.0 * st.radiusAt(0.5 * (st.node_s[size_t(i)] + st.node_s[size_t(i) + 1])));
  return st;
}

void addStalk(const GrassStalk& st, double detail, int sides, SurfaceModel& model) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> rad;
  const double ds = 0.004 / detail;
  for (double s = -kBelowSoil; s < st.length; s += ds) pts.push_back(st.axis.at(s + kBelowSoil)), rad.push_back(st.radiusAt(s));
  pts.push_back(st.axis.at(st.length + kBelowSoil));
  rad.push_back(0.0);
  model.addPart("stalk", tubeAlong(pts, rad, sides), {st.sp.stalk_color, st.sp.stalk_ir});
}

// The blade of leaf i of `leaves` (f: 0 lowest, 1 top), drawn in a fixed order from rng.
LeafShape grassLeaf(const PlantSpecies& sp, SeededRng& rng, int i, int leaves, double azimuth0, double twist_sign) {
  const double f = leaves > 1 ? double(i) / (leaves - 1) : 0.0;
  LeafShape L;
  L.width_profile = grassBladeWidth;
  L.azimuth = azimuth0 + i * sp.phyllotaxy_deg * kDeg + rng.uniform(-1, 1) * sp.phyllotaxy_jitter_deg * kDeg;
  L.length = (sp.leaf_length_min + (sp.leaf_length_max - sp.leaf_length_min) * std::sin(M_PI * (i + 1.0) / (leaves + 1.0))) *
             rng.uniform(0.92, 1.08);
  const double lf = std::clamp((L.length - sp.leaf_length_min) / std::max(1e-9, sp.leaf_length_max - sp.leaf_length_min), 0.0, 1.0);
  L.width = (sp.leaf_width_min + (sp.leaf_width_max - sp.leaf_width_min) * lf) * rng.uniform(0.92, 1.08);
  L.widest = sp.widest_at;
  L.elevation0 = (90.0 - (sp.insertion_deg_low + (sp.insertion_deg_high - sp.insertion_deg_low) * f)) * kDeg +
                 rng.uniform(-5, 5) * kDeg;
  L.droop = sp.tip_droop_deg * kDeg * (L.length / sp.leaf_length_max) * (1.0 - 0.5 * f) * rng.uniform(0.8, 1.2);
  L.drift = rng.uniform(-10, 10) * kDeg;
  L.twist = twist_sign * sp.twist_deg * kDeg * rng.uniform(0.7, 1.3);
  L.fold = sp.fold_deg * kDeg;
  return L;
}

// The sheath wraps the stalk from the node up; the blade leaves the stalk at its top.
void addLeaf(const GrassStalk& st, int node, int i, LeafShape L, double detail, int sides, GeneratedPlant& out) {
  const PlantSpecies& sp = st.sp;
  const int n = int(st.node_s.size()) - 1;
  const double s0 = st.node_s[size_t(node)] + kBelowSoil;  // axis parameter
  const double above = node < n ? out.traits.internode_length[size_t(node)] : kTopLeafRoom;
  const double sheath_len = sp.sheath_fraction * above;
  std::vector<Eigen::Vector3d> pts;
  std::vector<double> rad;
  for (int k = 0; k <= 8; ++k) {
    const double s = s0 + sheath_len * k / 8.0;
    pts.push_back(st.axis.at(s));
    rad.push_back(st.radiusAt(s - kBelowSoil) * 1.08 + 0.0012);
  }
  char name[32];
  std::snprintf(name, sizeof name, "%02d", i);
  out.model.addPart(std::string("sheath_") + name, tubeAlong(pts, rad, sides),
                    {0.5f * (sp.stalk_color + sp.leaf_color), 0.5f * (sp.stalk_ir + sp.leaf_ir)});
  L.base = pts.back() + rad.back() * Eigen::Vector3d(std::cos(L.azimuth), std::sin(L.azimuth), 0);
  const int sections = std::max(10, int(std::lround(60 * detail)));
  const int across = 2 * std::max(2, int(std::lround(3 * detail)));
  out.model.addPart(std::string("leaf_") + name, makeBlade(L, sections, across), {sp.leaf_color, sp.leaf_ir});
  out.traits.leaves.push_back({L.length, L.width, bladeArea(L), L.base.z(), azimuthDeg(L.azimuth), L.elevation0 / kDeg});
}

void checkGrassSpecies(const PlantSpecies& sp) {
  if (sp.internodes_min < 2 || sp.internodes_max < sp.internodes_min || !(sp.internode_length > 0) ||
      !(sp.leaf_length_min > 0) || sp.leaf_length_max < sp.leaf_length_min || !(sp.leaf_width_min > 0))
    throw std::invalid_argument("generatePlant: species '" + sp.name + "' has impossible parameters");
}

}  // namespace

GeneratedPlant generatePlant(const PlantSpecies& sp, uint64_t seed, double detail) {
  if (!(detail > 0) || detail > 50) throw std::invalid_argument("generatePlant: detail must be in (0, 50]");
  if (sp.form == PlantForm::Broadleaf) return generateBroadleafPlant(sp, seed, detail);
  checkGrassSpecies(sp);
  SeededRng rng(seed);
  GeneratedPlant out;
  out.traits.species = sp.name;
  out.traits.seed = seed;
  const GrassStalk stalk = growStalk(sp, rng, out.traits);
  const int sides = std::max(8, int(std::lround(16 * std::sqrt(detail))));
  addStalk(stalk, detail, sides, out.model);
  // Leaves at the nodes, alternating sides.
  const int n = int(stalk.node_s.size()) - 1;
  const int first = std::clamp(sp.first_leaf_node, 1, n);
  const int leaves = n - first + 1;
  const double azimuth0 = rng.uniform(0, 2 * M_PI);
  const double twist_sign = rng.uniform() < 0.5 ? -1 : 1;
  for (int i = 0; i < leaves; ++i)
    addLeaf(stalk, first + i, i, grassLeaf(sp, rng, i, leaves, azimuth0, twist_sign), detail, sides, out);
  addPot(sp, detail, out.model);
  for (const auto& v : out.model.mesh.vertices) out.traits.height = std::max(out.traits.height, double(v.z()));
  out.traits.projected_area = topViewArea(out.model);
  return out;
}

}  // namespace plantrec
