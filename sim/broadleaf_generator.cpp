// The broadleaf form of the plant generator (pepper): a main stem of internodes that forks
// into branches; at every node one leaf on a petiole, in a spiral of `phyllotaxy_deg`.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "capture/random.hpp"
#include "sim/plant_generator.hpp"
#include "sim/plant_geometry.hpp"

namespace plantrec {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kPetioleRadius = 0.0012;  // m: pepper petioles are 2–3 mm thick
constexpr double kAxisStep = 0.002;        // m between the points of a stem's axis

// An ovate blade: zero at both ends, widest (1) at `widest`: sin(π x^p) with p chosen so
// that x = widest maps to ½.
double ovateWidth(double x, double widest) {
  const double p = std::log(0.5) / std::log(widest);
  return std::sin(M_PI * std::pow(std::clamp(x, 0.0, 1.0), p));
}

// A stem segment: points every kAxisStep from `start` along a direction that bends by
// `curvature` rad/m about `bend_axis`; returns the end direction in `dir`.
std::vector<Eigen::Vector3d> stemAxis(const Eigen::Vector3d& start, Eigen::Vector3d& dir, double length,
                                      double curvature, const Eigen::Vector3d& bend_axis) {
  std::vector<Eigen::Vector3d> pts{start};
  const int n = std::max(2, int(std::ceil(length / kAxisStep)));
  for (int i = 0; i < n; ++i) {
    pts.push_back(pts.back() + (length / n) * dir);
    dir = (Eigen::AngleAxisd(curvature * length / n, bend_axis) * dir).normalized();
  }
  return pts;
}

struct Node {
  Eigen::Vector3d position;
  double leaf_scale;  // 0..1: small leaves at the base and the tips
};

// A stem of `internodes` internodes from `start`: tube into `model`, its nodes into `nodes`.
void addStem(const PlantSpecies& sp, const std::string& name, Eigen::Vector3d start, Eigen::Vector3d dir,
             int internodes, double internode_length, double r0, double r1, int sides, SeededRng& rng,
             SurfaceModel& model, std::vector<Node>& nodes, PlantTraits* traits) {
  const Eigen::Vector3d bend_axis = dir.unitOrthogonal();
  std::vector<Eigen::Vector3d> pts{start};
  for (int i = 0; i < internodes; ++i) {
    const double len = internode_length * rng.uniform(0.85, 1.15);
    const auto seg = stemAxis(pts.back(), dir, len, rng.uniform(0, sp.curvature_max), bend_axis);
    pts.insert(pts.end(), seg.begin() + 1, seg.end());
    nodes.push_back({pts.back(), 0.0});
    if (traits) {
      traits->internode_length.push_back(len);
      traits->stalk_diameter.push_back(2 * (r0 + (r1 - r0) * (i + 0.5) / internodes));
    }
  }
  std::vector<double> rad;
  for (size_t k = 0; k < pts.size(); ++k) rad.push_back(r0 + (r1 - r0) * double(k) / double(pts.size() - 1));
  model.addPart(name, tubeAlong(pts, rad, sides), {sp.stalk_color, sp.stalk_ir});
}

// One leaf at a node: a petiole, then an ovate blade that arches down towards its tip.
void addLeaf(const PlantSpecies& sp, const Node& node, double azimuth, int index, double detail, SeededRng& rng,
             SurfaceModel& model, PlantTraits& traits) {
  const BroadleafShape& b = sp.broadleaf;
  LeafShape L;
  L.width_profile = ovateWidth;
  L.widest = sp.widest_at;
  L.length = (sp.leaf_length_min + (sp.leaf_length_max - sp.leaf_length_min) * node.leaf_scale) * rng.uniform(0.9, 1.1);
  L.width = (sp.leaf_width_min + (sp.leaf_width_max - sp.leaf_width_min) * node.leaf_scale) * rng.uniform(0.9, 1.1);
  const double elevation = (b.leaf_elevation_deg + rng.uniform(-10, 10)) * kDeg;
  const Eigen::Vector3d dir(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  const double petiole = b.petiole_fraction * L.length;
  std::vector<Eigen::Vector3d> axis;
  for (int k = 0; k <= 6; ++k) axis.push_back(node.position + petiole * k / 6.0 * dir);
  char name[32];
  std::snprintf(name, sizeof name, "%02d", index);
  model.addPart(std::string("petiole_") + name, tubeAlong(axis, std::vector<double>(axis.size(), kPetioleRadius), 6),
                {sp.stalk_color, sp.stalk_ir});
  L.base = axis.back();
  L.azimuth = azimuth;
  L.elevation0 = 0.5 * elevation;
  L.droop = sp.tip_droop_deg * kDeg * rng.uniform(0.7, 1.3);
  L.drift = rng.uniform(-8, 8) * kDeg;
  L.twist = rng.uniform(-1, 1) * sp.twist_deg * kDeg;
  L.fold = sp.fold_deg * kDeg;
  const int sections = std::max(8, int(std::lround(24 * detail)));
  const int across = 2 * std::max(3, int(std::lround(4 * detail)));
  model.addPart(std::string("leaf_") + name, makeBlade(L, sections, across), {sp.leaf_color, sp.leaf_ir});
  traits.leaves.push_back({L.length, L.width, bladeArea(L), node.position.z(), azimuthDeg(azimuth), L.elevation0 / kDeg});
}

}  // namespace

GeneratedPlant generateBroadleafPlant(const PlantSpecies& sp, uint64_t seed, double detail) {
  const BroadleafShape& b = sp.broadleaf;
  SeededRng rng(seed);
  GeneratedPlant out;
  out.traits.species = sp.name;
  out.traits.seed = seed;
  const int sides = std::max(8, int(std::lround(12 * std::sqrt(detail))));
  const double lean = rng.uniform(0, sp.lean_max_deg) * kDeg, lean_az = rng.uniform(0, 2 * M_PI);
  Eigen::Vector3d dir = Eigen::AngleAxisd(lean, Eigen::Vector3d(-std::sin(lean_az), std::cos(lean_az), 0)) * Eigen::Vector3d::UnitZ();
  std::vector<Node> nodes;
  const int n = rng.uniformInt(sp.internodes_min, sp.internodes_max);
  const double r_base = 0.5 * sp.stalk_diameter_base, r_fork = 0.5 * sp.stalk_diameter_top;
  addStem(sp, "stalk", {0, 0, -0.02}, dir, n, sp.internode_length, r_base, r_fork, sides, rng, out.model, nodes, &out.traits);
  const Eigen::Vector3d fork = nodes.back().position;
  const int branches = rng.uniformInt(b.branches_min, b.branches_max);
  const double az0 = rng.uniform(0, 2 * M_PI);
  for (int k = 0; k < branches; ++k) {
    const double az = az0 + 2 * M_PI * (k + rng.uniform(-0.1, 0.1)) / branches;
    const double tilt = (b.branch_angle_deg + rng.uniform(-8, 8)) * kDeg;
    const Eigen::Vector3d bdir(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az), std::cos(tilt));
    addStem(sp, "branch_" + std::to_string(k), fork, bdir, b.branch_internodes, b.branch_internode_length, 0.8 * r_fork,
            0.5 * r_fork, sides, rng, out.model, nodes, nullptr);
  }
  // Leaves from `first_leaf_node` up: largest in the middle of the main stem, smaller at the tips.
  const int main_nodes = n;
  double azimuth = rng.uniform(0, 2 * M_PI);
  int leaf = 0;
  for (size_t i = size_t(std::max(0, sp.first_leaf_node - 1)); i < nodes.size(); ++i) {
    const bool on_branch = int(i) >= main_nodes;
    const double f = on_branch ? 0.4 + 0.6 * double((i - main_nodes) % size_t(b.branch_internodes)) / std::max(1, b.branch_internodes - 1)
                               : double(i) / std::max(1, main_nodes - 1);
    nodes[i].leaf_scale = std::clamp(on_branch ? 1.0 - 0.6 * f : 0.5 + 0.5 * f, 0.0, 1.0);
    azimuth += (sp.phyllotaxy_deg + rng.uniform(-1, 1) * sp.phyllotaxy_jitter_deg) * kDeg;
    addLeaf(sp, nodes[i], azimuth, leaf++, detail, rng, out.model, out.traits);
  }
  addPot(sp, detail, out.model);
  for (const auto& v : out.model.mesh.vertices) out.traits.height = std::max(out.traits.height, double(v.z()));
  out.traits.projected_area = topViewArea(out.model);
  return out;
}

}  // namespace plantrec
