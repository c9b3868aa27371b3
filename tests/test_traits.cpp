// traits/: the soil reference, organs and traits of constructed plants with known answers, of a
// generated plant from its own mesh, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "capture/random.hpp"
#include "eval/trait_error.hpp"
#include "sim/plant_generator.hpp"
#include "traits/plant_measurement.hpp"
#include "traits/voxel_graph.hpp"

using namespace plantrec;

namespace {

constexpr double kSpacing = 0.002;  // m between samples, as a fused cloud's grid

void addPoint(PointCloud& c, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  c.points.push_back(p.cast<float>());
  c.normals.push_back(n.normalized().cast<float>());
}

// A pot: a wall of radius r from z = 0 to `rim`, soil at `soil` inside it.
void addPot(PointCloud& c, double r, double rim, double soil) {
  for (double z = 0; z <= rim; z += kSpacing)
    for (double a = 0; a < 2 * M_PI; a += kSpacing / r) addPoint(c, {r * std::cos(a), r * std::sin(a), z}, {std::cos(a), std::sin(a), 0});
  for (double x = -r; x <= r; x += kSpacing)
    for (double y = -r; y <= r; y += kSpacing)
      if (std::hypot(x, y) < r) addPoint(c, {x, y, soil}, {0, 0, 1});
}

void addStem(PointCloud& c, double radius, double z0, double z1) {
  for (double z = z0; z <= z1; z += kSpacing)
    for (double a = 0; a < 2 * M_PI; a += kSpacing / radius)
      addPoint(c, {radius * std::cos(a), radius * std::sin(a), z}, {std::cos(a), std::sin(a), 0});
}

struct FlatLeaf {
  double height, azimuth_deg, inclination_deg, length, width;
  double area() const { return M_PI / 4 * length * width; }  // an ellipse
};

// A flat elliptical blade from the stem's surface, rising at its inclination towards its azimuth.
void addLeaf(PointCloud& c, const FlatLeaf& l, double stem_radius) {
  const double phi = l.azimuth_deg * M_PI / 180, alpha = l.inclination_deg * M_PI / 180;
  const Eigen::Vector3d d(std::cos(alpha) * std::cos(phi), std::cos(alpha) * std::sin(phi), std::sin(alpha));
  const Eigen::Vector3d e(-std::sin(phi), std::cos(phi), 0), n = d.cross(e);
  const Eigen::Vector3d base = Eigen::Vector3d(stem_radius * std::cos(phi), stem_radius * std::sin(phi), l.height);
  for (double u = 0; u <= l.length; u += kSpacing) {
    const double half = 0.5 * l.width * std::sqrt(std::max(0.0, 1 - std::pow((u - l.length / 2) / (l.length / 2), 2)));
    for (double v = -half; v <= half; v += kSpacing) addPoint(c, base + u * d + v * e, n);
  }
}

const std::vector<FlatLeaf> kLeaves = {{0.30, 20, 30, 0.30, 0.05}, {0.45, 200, 45, 0.25, 0.04}, {0.60, 110, 15, 0.35, 0.06}};
constexpr double kStemRadius = 0.012, kSoil = 0.20, kRim = 0.22, kPotRadius = 0.12, kStemTop = 0.70;

PointCloud constructedPlant() {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  addStem(c, kStemRadius, kSoil, kStemTop);
  for (const auto& l : kLeaves) addLeaf(c, l, kStemRadius);
  return c;
}

}  // namespace

// The graph's edges are those of the plain nested loop over every offset within ±reach voxels
// (dz, then dy, then dx ascending; the order Dijkstra's ties follow), on a cloud with gaps,
// negative coordinates and rows of many voxels.
TEST(VoxelGraph, EdgesAreEveryVoxelWithinReachInOffsetOrder) {
  SeededRng rng(7);
  PointCloud c;
  for (int i = 0; i < 3000; ++i)
    c.points.emplace_back(float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-0.03, 0.02)), float(rng.uniform(-0.01, 0.04)));
  for (int i = 0; i < 200; ++i) c.points.emplace_back(float(rng.uniform(0.3, 0.31)), 0.1f, float(rng.uniform(0, 0.05)));
  constexpr double kVoxel = 0.005;
  const int reach = 2;
  const VoxelGraph g = buildVoxelGraph(c, kVoxel, reach);
  ASSERT_EQ(g.point_node.size(), c.size());
  std::map<std::tuple<int, int, int>, uint32_t> node_at;
  for (size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector3i v = (c.points[i].cast<double>() / kVoxel).array().floor().cast<int>();
    node_at[{v.x(), v.y(), v.z()}] = g.point_node[i];
  }
  ASSERT_EQ(node_at.size(), g.node.size());
  size_t edges = 0;
  for (const auto& [xyz, v] : node_at) {
    const auto [x, y, z] = xyz;
    std::vector<std::pair<uint32_t, double>> expected;
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          const auto w = node_at.find({x + dx, y + dy, z + dz});
          if (w != node_at.end() && w->second != v) expected.emplace_back(w->second, (g.node[v] - g.node[w->second]).norm());
        }
    ASSERT_EQ(g.edges[v], expected) << "node " << v << " at voxel " << x << " " << y << " " << z;
    edges += expected.size();
  }
  EXPECT_GT(edges, 20 * g.node.size()) << "a dense cloud: most voxels have many neighbours";
}

TEST(Traits, AConstructedPottedPlantMeasuresAsBuilt) {
  const PointCloud c = constructedPlant();
  const PlantMeasurement m = measurePlant(c);
  EXPECT_EQ(m.reference.kind, SoilReferenceKind::PotSoil);
  EXPECT_NEAR(m.reference.z, kSoil, 0.003);
  ASSERT_TRUE(m.reference.pot_radius.has_value());
  EXPECT_NEAR(*m.reference.pot_radius, kPotRadius, 0.005);
  EXPECT_NEAR(m.height_m, kStemTop - kSoil, 0.005);
  ASSERT_TRUE(m.stem_diameter_m.has_value());
  EXPECT_NEAR(*m.stem_diameter_m, 2 * kStemRadius, 0.001);
  ASSERT_EQ(m.leaves.size(), kLeaves.size());
  double area = 0;
  for (const auto& truth : kLeaves) {
    area += truth.area();
    // The measured leaf at this insertion height.
    const auto it = std::min_element(m.leaves.begin(), m.leaves.end(), [&](const LeafMeasurement& a, const LeafMeasurement& b) {
      return std::abs(a.insertion_height - (truth.height - kSoil)) < std::abs(b.insertion_height - (truth.height - kSoil));
    });
    SCOPED_TRACE("leaf at " + std::to_string(truth.height));
    EXPECT_NEAR(it->insertion_height, truth.height - kSoil, 0.02);
    EXPECT_NEAR(it->length, truth.length, 0.05 * truth.length);
    EXPECT_NEAR(it->max_width, truth.width, 0.1 * truth.width);
    EXPECT_NEAR(it->area, truth.area(), 0.1 * truth.area());
    EXPECT_NEAR(it->inclination_deg, truth.inclination_deg, 5);
    EXPECT_NEAR(std::remainder(it->azimuth_deg - truth.azimuth_deg, 360.0), 0, 5);
    EXPECT_EQ(it->petiole_length, 0.0);  // a blade from the stem
  }
  EXPECT_NEAR(m.leaf_area_m2, area, 0.1 * area);
  // Top view: the leaves' shadows (cos of their inclination) and the stem's disc.
  double projected = M_PI * kStemRadius * kStemRadius;
  for (const auto& l : kLeaves) projected += l.area() * std::cos(l.inclination_deg * M_PI / 180);
  EXPECT_NEAR(m.projected_area_m2, projected, 0.05 * projected);
  EXPECT_GT(m.convex_hull_volume_m3, 0.0);
  // The box of the plant alone (stem and leaves, without the pot), z from the soil.
  PointCloud alone;
  addStem(alone, kStemRadius, kSoil, kStemTop);
  for (const auto& l : kLeaves) addLeaf(alone, l, kStemRadius);
  const Eigen::Vector3f extent = alone.bounds().sizes();
  EXPECT_NEAR(m.bounding_box_m.x(), extent.x(), 0.005);
  EXPECT_NEAR(m.bounding_box_m.y(), extent.y(), 0.005);
  EXPECT_NEAR(m.bounding_box_m.z(), kStemTop - kSoil, 0.005);
}

TEST(Traits, ABladeScatteredAsAFusedCloudKeepsItsWidthAndArea) {
  // A fused cloud's points scatter about the blade by a millimetre or two (each view's noise, the
  // views' residual misalignment, flying pixels at the rim): the blade's outermost points lie 2–3
  // scatter widths beyond its edges. Widths and areas stay within 10 % (from the extremes the
  // areas were 10–13 % over).
  PointCloud c = constructedPlant();
  SeededRng rng(7);
  constexpr double kScatter = 0.0015;  // m, each axis
  for (auto& p : c.points) p += Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).cast<float>() * float(kScatter);
  const PlantMeasurement m = measurePlant(c);
  ASSERT_EQ(m.leaves.size(), kLeaves.size());
  for (const auto& truth : kLeaves) {
    const auto it = std::min_element(m.leaves.begin(), m.leaves.end(), [&](const LeafMeasurement& a, const LeafMeasurement& b) {
      return std::abs(a.insertion_height - (truth.height - kSoil)) < std::abs(b.insertion_height - (truth.height - kSoil));
    });
    SCOPED_TRACE("leaf at " + std::to_string(truth.height));
    EXPECT_NEAR(it->max_width, truth.width, 0.1 * truth.width);
    EXPECT_NEAR(it->area, truth.area(), 0.1 * truth.area());
  }
}

// Leaves that leave the stem side by side (a whorl) touch for their first centimetres, beyond
// the stem's cut: one connected piece, told apart where it branches; a short spur off a blade (a
// torn edge) is no leaf.
TEST(Traits, LeavesLeavingTheStemTogetherAreToldApartAndASpurIsNoLeaf) {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  addStem(c, kStemRadius, kSoil, kStemTop);
  const std::vector<FlatLeaf> together = {{0.60, 80, 30, 0.30, 0.04}, {0.60, 100, 40, 0.35, 0.04}};
  for (const auto& l : together) addLeaf(c, l, kStemRadius);
  addLeaf(c, {0.40, 270, 10, 0.30, 0.05}, kStemRadius);
  // The spur: 3 cm on sideways from the edge of that blade's middle (half width 25 mm there).
  const double tilt = 10 * M_PI / 180, y = -kStemRadius - 0.15 * std::cos(tilt), z = 0.40 + 0.15 * std::sin(tilt);
  for (double x = 0.025; x < 0.055; x += kSpacing)
    for (double dy = -0.005; dy <= 0.005; dy += kSpacing) addPoint(c, {x, y + dy, z}, {0, 0, 1});
  const PlantMeasurement m = measurePlant(c);
  ASSERT_EQ(m.leaves.size(), together.size() + 1);
  for (const auto& truth : together) {
    const auto it = std::min_element(m.leaves.begin(), m.leaves.end(), [&](const LeafMeasurement& a, const LeafMeasurement& b) {
      return std::abs(std::remainder(a.azimuth_deg - truth.azimuth_deg, 360.0)) < std::abs(std::remainder(b.azimuth_deg - truth.azimuth_deg, 360.0));
    });
    SCOPED_TRACE("leaf at azimuth " + std::to_string(truth.azimuth_deg));
    EXPECT_NEAR(std::remainder(it->azimuth_deg - truth.azimuth_deg, 360.0), 0, 10);
    EXPECT_NEAR(it->length, truth.length, 0.1 * truth.length);
    EXPECT_NEAR(it->area, truth.area(), 0.3 * truth.area());
  }
}

namespace {
// A blade (azimuth 0) at the end of a 3 mm wide strip `strip` long from the stem's surface, the
// strip at the blade's inclination: a petiole, or a blade's base half hidden at the stem.
void addBladeOnStrip(PointCloud& c, const FlatLeaf& blade, double strip) {
  const double alpha = blade.inclination_deg * M_PI / 180;
  const Eigen::Vector3d d(std::cos(alpha), 0, std::sin(alpha));
  for (double u = 0; u < strip; u += kSpacing)
    for (double v = -0.0015; v <= 0.0015; v += kSpacing / 2) addPoint(c, Eigen::Vector3d(kStemRadius, v, blade.height) + u * d, {0, 0, 1});
  FlatLeaf shifted = blade;
  shifted.height += strip * std::sin(alpha);
  addLeaf(c, shifted, kStemRadius + strip * std::cos(alpha));
}
}  // namespace

// A broadleaf's leaf: a 3 cm petiole (3 mm thick), then its blade; length and area are the blade's.
TEST(Traits, APetioleIsMeasuredApartFromTheBlade) {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  addStem(c, kStemRadius, kSoil, kStemTop);
  constexpr double kPetiole = 0.03;
  const FlatLeaf blade{0.40, 0, 15, 0.08, 0.04};
  addBladeOnStrip(c, blade, kPetiole);
  const PlantMeasurement m = measurePlant(c);
  ASSERT_EQ(m.leaves.size(), 1u);
  const LeafMeasurement& l = m.leaves[0];
  EXPECT_NEAR(l.petiole_length, kPetiole, 0.01);
  EXPECT_NEAR(l.length, blade.length, 0.1 * blade.length);
  EXPECT_NEAR(l.area, blade.area(), 0.15 * blade.area());
  EXPECT_NEAR(l.insertion_height, blade.height - kSoil, 0.01);
}

// A grass holds its blades on no petiole: one blade of three whose start looks narrow (half
// hidden where it leaves the stem) is measured whole.
TEST(Traits, OneNarrowStartAmongBladesOnTheStemIsNoPetiole) {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  addStem(c, kStemRadius, kSoil, kStemTop);
  constexpr double kNarrow = 0.03;
  const FlatLeaf narrow{0.40, 0, 15, 0.08, 0.04};
  addBladeOnStrip(c, narrow, kNarrow);
  addLeaf(c, FlatLeaf{0.50, 120, 0, 0.09, 0.04}, kStemRadius);
  addLeaf(c, FlatLeaf{0.60, 240, 0, 0.10, 0.05}, kStemRadius);
  const PlantMeasurement m = measurePlant(c);
  ASSERT_EQ(m.leaves.size(), 3u);
  for (const auto& l : m.leaves) {
    EXPECT_EQ(l.petiole_length, 0.0) << "leaf at " << l.insertion_height;
    if (std::abs(l.insertion_height - (narrow.height - kSoil)) < 0.01) {
      EXPECT_NEAR(l.length, narrow.length + kNarrow, 0.1 * narrow.length);
    }
  }
}

// A fused model loses 2–3 mm petioles: blades that begin 3 cm off the stem, most of a plant's
// leaves, are measured as blades on unseen petioles.
TEST(Traits, BladesMostlyStartingOffTheStemHangOnUnseenPetioles) {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  addStem(c, kStemRadius, kSoil, kStemTop);
  constexpr double kUnseen = 0.03;
  const std::vector<FlatLeaf> blades = {{0.35, 0, 0, 0.09, 0.04}, {0.45, 120, 0, 0.08, 0.04}, {0.55, 240, 0, 0.10, 0.05}};
  for (const auto& l : blades) addLeaf(c, l, kStemRadius + kUnseen);
  const PlantMeasurement m = measurePlant(c);
  ASSERT_EQ(m.leaves.size(), blades.size());
  for (const auto& l : m.leaves) {
    const auto truth = std::min_element(blades.begin(), blades.end(), [&](const FlatLeaf& a, const FlatLeaf& b) {
      return std::abs(a.height - kSoil - l.insertion_height) < std::abs(b.height - kSoil - l.insertion_height);
    });
    EXPECT_NEAR(l.petiole_length, kUnseen, 0.01);
    EXPECT_NEAR(l.length, truth->length, 0.1 * truth->length);
    EXPECT_NEAR(l.area, truth->area(), 0.15 * truth->area());
  }
}

// The top of a grass: the stem ends where its last leaf rises out of it, rolled (a U across, as
// a young sugarcane or maize leaf leaves the whorl). A horizontal slice of that leaf is as round
// as a stem's, so the trace would follow it up and take it for stem; it leaves the stem's line,
// and there the stem ends.
TEST(Traits, TheStemEndsWhereARolledLeafLeavesItsLine) {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  constexpr double kTop = 0.60, kLength = 0.25, kRoll = 0.008;
  addStem(c, kStemRadius, kSoil, kTop);
  addLeaf(c, {0.40, 200, 30, 0.30, 0.05}, kStemRadius);
  for (double inclination : {50.0, 70.0}) {  // a leaf 40° off the stem's line, and a steep one
    PointCloud plant = c;
    const double alpha = inclination * M_PI / 180;
    const Eigen::Vector3d d(std::cos(alpha), 0, std::sin(alpha)), e(0, 1, 0), up = d.cross(e).normalized();
    for (double u = 0; u <= kLength; u += kSpacing)
      for (double t = 0.25 * M_PI; t <= 1.75 * M_PI; t += kSpacing / kRoll) {  // open towards `up`
        const Eigen::Vector3d radial = std::sin(t) * e - std::cos(t) * up;
        addPoint(plant, Eigen::Vector3d(0, 0, kTop) + u * d + kRoll * radial, radial);
      }
    SCOPED_TRACE("inclination " + std::to_string(inclination));
    const PlantMeasurement m = measurePlant(plant);
    EXPECT_NEAR(m.stem_height_m, kTop - kSoil, 0.04);
    ASSERT_EQ(m.leaves.size(), 2u);
    const auto rolled = std::max_element(m.leaves.begin(), m.leaves.end(), [](const auto& a, const auto& b) {
      return a.insertion_height < b.insertion_height;
    });
    EXPECT_NEAR(rolled->length, kLength, 0.15 * kLength);
    EXPECT_NEAR(rolled->inclination_deg, inclination, 10);
  }
}

// Two leaves whose blades cross (one rising, one drooping, on the same side) are one piece with
// four arms: never four leaves.
TEST(Traits, CrossingLeavesAreNotCutIntoTheirFourArms) {
  PointCloud c;
  addPot(c, kPotRadius, kRim, kSoil);
  addStem(c, kStemRadius, kSoil, kStemTop);
  addLeaf(c, {0.40, 90, 10, 0.35, 0.04}, kStemRadius);
  addLeaf(c, {0.45, 90, -10, 0.35, 0.04}, kStemRadius);  // meets the first 14 cm out
  const PlantMeasurement m = measurePlant(c);
  EXPECT_GE(m.leaves.size(), 1u);
  EXPECT_LE(m.leaves.size(), 2u);
}

TEST(Traits, WithoutAPotHeightsAreFromTheFloor) {
  PointCloud c;
  for (double x = -0.3; x <= 0.3; x += 0.004)
    for (double y = -0.3; y <= 0.3; y += 0.004) addPoint(c, {x, y, 0}, {0, 0, 1});  // floor remnant
  addStem(c, kStemRadius, 0, 0.5);
  const PlantMeasurement m = measurePlant(c);
  EXPECT_EQ(m.reference.kind, SoilReferenceKind::Floor);
  EXPECT_NEAR(m.height_m, 0.5, 0.005);
  ASSERT_TRUE(m.stem_diameter_m.has_value());
  EXPECT_NEAR(*m.stem_diameter_m, 2 * kStemRadius, 0.001);
  EXPECT_EQ(m.leaves.size(), 0u);
}

// A model that holds more of one side of the pot's foot (floor kept beside it, one side seen
// more): the median of the foot is off the pot's centre; the pot is found about the circle
// through the foot, and heights are from its soil, not the floor.
TEST(Traits, APotWhoseFootIsSeenMoreOnOneSideIsFound) {
  PointCloud c = constructedPlant();
  for (double x = kPotRadius + 0.01; x < 0.40; x += kSpacing)
    for (double y = -0.15; y <= 0.15; y += kSpacing) addPoint(c, {x, y, 0.002}, {0, 0, 1});
  const PlantMeasurement m = measurePlant(c);
  EXPECT_EQ(m.reference.kind, SoilReferenceKind::PotSoil);
  EXPECT_NEAR(m.reference.z, kSoil, 0.003);
  EXPECT_NEAR(m.reference.axis.norm(), 0, 0.01);
  EXPECT_NEAR(m.height_m, kStemTop - kSoil, 0.005);
}

TEST(Traits, ACircleFitGivesTheDiameterOfAnArc) {
  std::vector<Eigen::Vector2d> arc;
  for (double a = 0; a < M_PI / 2; a += 0.05) arc.emplace_back(0.3 + 0.015 * std::cos(a), -0.1 + 0.015 * std::sin(a));
  ASSERT_TRUE(circleDiameter(arc).has_value());
  EXPECT_NEAR(*circleDiameter(arc), 0.03, 1e-6);
  EXPECT_FALSE(circleDiameter({{0, 0}, {1, 1}}).has_value());
  EXPECT_FALSE(circleDiameter({{0, 0}, {1, 1}, {2, 2}}).has_value());  // collinear
}

TEST(Traits, AGeneratedSugarcaneFromItsOwnMeshIsWithinTheTargets) {
  const GeneratedPlant plant = generatePlant(plantSpecies("sugarcane"), 2);
  const PlantMeasurement m = measurePlant(surfaceSamples(plant.model.mesh));
  const TraitError e = compareTraits(m, plant.traits);
  EXPECT_EQ(m.reference.kind, SoilReferenceKind::PotSoil);
  EXPECT_LT(std::abs(e.height_error), 0.01);
  ASSERT_TRUE(e.stem_diameter_error.has_value());
  EXPECT_LT(std::abs(*e.stem_diameter_error), 0.002);
  EXPECT_EQ(e.leaf_count, e.true_leaf_count);
  int within = 0;
  for (const auto& l : e.leaves) within += std::abs(l.length_error) < 0.05 * plant.traits.leaves[size_t(l.truth)].length;
  EXPECT_GE(within, e.true_leaf_count - 2) << "leaves within 5 % of their length";
  // The top view of its narrow blades: a raster counting every crossed cell is 15-20 % over.
  ASSERT_TRUE(e.projected_area_error.has_value());
  EXPECT_LT(std::abs(*e.projected_area_error), 0.05 * plant.traits.projected_area);
}

TEST(Traits, BadModelsAreRefusedWithAReason) {
  EXPECT_THROW(measurePlant(PointCloud{}), std::invalid_argument);
  PointCloud pot;
  addPot(pot, kPotRadius, kRim, kSoil);
  try {
    measurePlant(pot);
    ADD_FAILURE() << "a pot without a plant was measured";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no plant"), std::string::npos) << e.what();
  }
}
