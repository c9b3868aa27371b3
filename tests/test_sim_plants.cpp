// sim/plant_generator and the glTF round trip: plants as the traits say, files that read back.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "capture/atomic_file.hpp"
#include "capture/ply_io.hpp"
#include "capture/surface_model.hpp"
#include "sim/plant_generator.hpp"
#include "test_support.hpp"

using namespace plantrec;

TEST(PlantGenerator, SugarcaneHasTheStructureItsTraitsDescribe) {
  const GeneratedPlant p = generatePlant(plantSpecies("sugarcane"), 5);
  const PlantTraits& t = p.traits;
  EXPECT_GE(t.internode_length.size(), 9u);
  EXPECT_EQ(t.stalk_diameter.size(), t.internode_length.size());
  EXPECT_GE(t.leaves.size(), 6u);
  for (const auto& l : t.leaves) {
    EXPECT_GE(l.length, 0.45);
    EXPECT_LE(l.length, 1.6);
    EXPECT_GE(l.width, 0.02);
    EXPECT_LE(l.width, 0.065);
  }
  for (size_t i = 1; i < t.stalk_diameter.size(); ++i) EXPECT_LT(t.stalk_diameter[i], t.stalk_diameter[i - 1] * 1.01);
  // The mesh's blade area is the traits' leaf area (one side), to discretisation accuracy.
  EXPECT_NEAR(p.model.partArea("leaf_"), t.totalLeafArea(), 0.02 * t.totalLeafArea());
  for (size_t i = 0; i < t.leaves.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "leaf_%02zu", i);
    EXPECT_NEAR(p.model.partArea(name), t.leaves[i].area, 0.03 * t.leaves[i].area) << name;
  }
  EXPECT_NEAR(p.model.mesh.bounds().max().z(), t.height, 1e-6);
}

TEST(PlantTraits, TheTopViewAreaIsThePlantsShadowFromAbove) {
  // A 10 cm square tilted 60° (shadow 0.005 m²), a second square half over it (adds 0.0025 m²
  // of its 0.005), and a pot part under both that is not the plant.
  auto square = [](double x0, double tilt_deg) {
    TriangleMesh m;
    const double c = 0.1 * std::cos(tilt_deg * M_PI / 180), s = 0.1 * std::sin(tilt_deg * M_PI / 180);
    m.vertices = {{float(x0), 0, 0}, {float(x0 + 0.1), 0, 0}, {float(x0 + 0.1), float(c), float(s)}, {float(x0), float(c), float(s)}};
    m.triangles = {{0, 1, 2}, {0, 3, 2}};  // either winding
    return m;
  };
  SurfaceModel model;
  model.addPart("leaf_00", square(0, 60), {});
  TriangleMesh flat = square(0.05, 0);
  for (auto& v : flat.vertices) v.y() *= 0.5f, v.z() = 0.2f;
  model.addPart("leaf_01", flat, {});
  TriangleMesh pot = square(-0.5, 0);
  for (auto& v : pot.vertices) v *= 10.0f;
  model.addPart("pot", pot, {});
  EXPECT_NEAR(topViewArea(model), 0.005 + 0.0025, 2e-4);
  // The generator writes it: a sugarcane's leaves, mostly rising, shade less than their area.
  const GeneratedPlant plant = generatePlant(plantSpecies("sugarcane"), 1);
  EXPECT_GT(plant.traits.projected_area, 0.1 * plant.traits.totalLeafArea());
  EXPECT_LT(plant.traits.projected_area, plant.traits.totalLeafArea());
}

TEST(PlantGenerator, SameSeedSamePlantOtherSeedOtherPlant) {
  const auto a = generatePlant(plantSpecies("sugarcane"), 9), b = generatePlant(plantSpecies("sugarcane"), 9);
  const auto c = generatePlant(plantSpecies("sugarcane"), 10);
  ASSERT_EQ(a.model.mesh.vertices.size(), b.model.mesh.vertices.size());
  EXPECT_EQ(a.model.mesh.vertices, b.model.mesh.vertices);
  EXPECT_NE(a.traits.height, c.traits.height);
}

TEST(PlantGenerator, MaizeIsAnotherShapeFromTheSameGenerator) {
  const auto cane = generatePlant(plantSpecies("sugarcane"), 2), maize = generatePlant(plantSpecies("maize"), 2);
  double cane_w = 0, maize_w = 0;
  for (const auto& l : cane.traits.leaves) cane_w += l.width / double(cane.traits.leaves.size());
  for (const auto& l : maize.traits.leaves) maize_w += l.width / double(maize.traits.leaves.size());
  EXPECT_GT(maize_w, 1.5 * cane_w) << "maize leaves are wider";
  EXPECT_THROW(plantSpecies("oak"), std::invalid_argument);
}

TEST(PlantGenerator, DetailScalesTheTriangleCount) {
  const auto coarse = generatePlant(plantSpecies("sugarcane"), 1, 1.0);
  const auto fine = generatePlant(plantSpecies("sugarcane"), 1, 5.0);
  EXPECT_LT(coarse.model.mesh.triangles.size(), 40000u);
  EXPECT_GT(fine.model.mesh.triangles.size(), 200000u);
  EXPECT_NEAR(fine.model.partArea("leaf_"), coarse.model.partArea("leaf_"), 0.02 * coarse.model.partArea("leaf_"));
}

TEST(Gltf, AGeneratedPlantReadsBackWithTheSameTrianglesBoundsAreaAndMaterials) {
  test::TempDir dir("gltf");
  const auto p = generatePlant(plantSpecies("sorghum"), 4);
  writeGlb(dir / "plant.glb", p.model);
  const SurfaceModel back = loadSurfaceModel(dir / "plant.glb");
  EXPECT_EQ(back.mesh.triangles.size(), p.model.mesh.triangles.size());
  EXPECT_EQ(back.part_names, p.model.part_names);
  EXPECT_TRUE(back.mesh.bounds().isApprox(p.model.mesh.bounds(), 1e-6f));
  EXPECT_NEAR(back.mesh.area(), p.model.mesh.area(), 1e-6 * p.model.mesh.area());
  EXPECT_NEAR(back.partArea("leaf_"), p.traits.totalLeafArea(), 0.02 * p.traits.totalLeafArea());
  ASSERT_EQ(back.materials.size(), p.model.materials.size());
  EXPECT_NEAR(back.materials.back().ir_reflectivity, p.model.materials.back().ir_reflectivity, 1e-6);
  EXPECT_TRUE(back.materials[0].base_color.isApprox(p.model.materials[0].base_color, 1e-6f));
}

TEST(Gltf, NodeTransformsAndVertexColoursOfAHandWrittenGltfAreApplied) {
  test::TempDir dir("gltf2");
  // One triangle, translated by (1, 2, 3) and scaled by 2 in its node; COLOR_0 red.
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0};
  test::writeBytes(dir / "tri.bin", std::string(reinterpret_cast<const char*>(data), sizeof data));
  test::writeBytes(dir / "tri.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"name": "leaf", "mesh": 0, "translation": [1, 2, 3], "scale": [2, 2, 2]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}}]}],
    "buffers": [{"uri": "tri.bin", "byteLength": 72}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"}]})");
  const SurfaceModel m = loadSurfaceModel(dir / "tri.gltf");
  ASSERT_EQ(m.mesh.triangles.size(), 1u);
  EXPECT_EQ(m.part_names[0], "leaf");
  // (1, 0, 0) scaled and moved to (3, 2, 3) in glTF's y-up world, which is (3, −3, 2) in ours (z up).
  EXPECT_TRUE(m.mesh.vertices[1].isApprox(Eigen::Vector3f(3, -3, 2))) << m.mesh.vertices[1].transpose();
  EXPECT_NEAR(m.mesh.area(), 2.0, 1e-6);
  ASSERT_EQ(m.mesh.colors.size(), 3u);
  EXPECT_EQ(m.mesh.colors[0], (Rgb{255, 0, 0}));
}

TEST(MeshLoading, ObjAndPlyMeshesAreRead) {
  test::TempDir dir("obj");
  test::writeBytes(dir / "q.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1/1 2/2 3/3 4/4\n");
  const SurfaceModel obj = loadSurfaceModel(dir / "q.obj");
  EXPECT_EQ(obj.mesh.triangles.size(), 2u);
  EXPECT_NEAR(obj.mesh.area(), 1.0, 1e-9);
  writePlyMesh(dir / "q.ply", obj.mesh);
  EXPECT_NEAR(loadSurfaceModel(dir / "q.ply").mesh.area(), 1.0, 1e-9);
}

TEST(MeshLoading, MissingCorruptAndEmptyMeshesAreRefusedWithTheirName) {
  test::TempDir dir("badmesh");
  auto errorOf = [](const std::filesystem::path& p) {
    try {
      loadSurfaceModel(p);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(errorOf(dir / "none.glb").find("does not exist"), std::string::npos);
  test::writeBytes(dir / "bad.glb", "glTF this is not a binary gltf at all");
  EXPECT_NE(errorOf(dir / "bad.glb").find("bad.glb: cannot read glTF"), std::string::npos) << errorOf(dir / "bad.glb");
  const auto p = generatePlant(plantSpecies("sugarcane"), 1);
  writeGlb(dir / "cut.glb", p.model);
  const std::string bytes = readFileBytes(dir / "cut.glb");
  test::writeBytes(dir / "cut.glb", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(errorOf(dir / "cut.glb").find("cut.glb"), std::string::npos);
  test::writeBytes(dir / "empty.obj", "v 0 0 0\nv 1 0 0\n");
  EXPECT_NE(errorOf(dir / "empty.obj").find("no triangles"), std::string::npos);
  test::writeBytes(dir / "zero.glb", "");
  EXPECT_NE(errorOf(dir / "zero.glb").find("empty"), std::string::npos);
  test::writeBytes(dir / "x.stl", "solid");
  EXPECT_NE(errorOf(dir / "x.stl").find("unsupported"), std::string::npos);
}

TEST(PlantGenerator, PepperIsABranchingBroadleafInABlackPot) {
  const auto p = generatePlant(plantSpecies("pepper"), 2);
  EXPECT_EQ(p.traits.species, "pepper");
  EXPECT_GT(p.traits.height, 0.2);
  EXPECT_LT(p.traits.height, 0.5);
  EXPECT_GE(p.traits.leaves.size(), 8u);
  int branches = 0, petioles = 0;
  for (size_t i = 0; i < p.model.part_names.size(); ++i) {
    const std::string& n = p.model.part_names[i];
    branches += n.rfind("branch_", 0) == 0;
    petioles += n.rfind("petiole_", 0) == 0;
    if (n == "pot") {
      EXPECT_LT(p.model.materials[i].ir_reflectivity, 0.1f) << "black plastic";
    }
  }
  EXPECT_GE(branches, 2);
  EXPECT_EQ(size_t(petioles), p.traits.leaves.size());
  for (const auto& l : p.traits.leaves) {
    // Ovate blades: broad (length / width 1.5–3), area about 0.6–0.7 of length x width.
    EXPECT_GT(l.length / l.width, 1.2);
    EXPECT_LT(l.length / l.width, 3.5);
    EXPECT_NEAR(l.area / (l.length * l.width), 0.65, 0.12);
  }
  EXPECT_NEAR(p.traits.totalLeafArea(), p.model.partArea("leaf_"), 0.03 * p.traits.totalLeafArea());
  const auto again = generatePlant(plantSpecies("pepper"), 2);
  EXPECT_EQ(again.model.mesh.vertices.size(), p.model.mesh.vertices.size());
  EXPECT_EQ(again.traits.height, p.traits.height);
}

TEST(Gltf, OurFilesStandUpInYUpViewersAndYUpFilesStandUpInOurs) {
  test::TempDir dir("gltf-up");
  const auto p = generatePlant(plantSpecies("sugarcane"), 3);
  writeGlb(dir / "plant.glb", p.model);
  // Read the file as a viewer does: the JSON chunk of the GLB, the root node's rotation applied
  // to every POSITION accessor's bounds; the plant's height must lie along +Y.
  const std::string glb = readFileBytes(dir / "plant.glb");
  ASSERT_GT(glb.size(), 20u);
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const auto j = nlohmann::json::parse(glb.substr(20, json_length));
  const auto& scene = j.at("scenes").at(0).at("nodes");
  ASSERT_EQ(scene.size(), 1u) << "one root node";
  const auto& root = j.at("nodes").at(scene.at(0).get<size_t>());
  const auto q = root.at("rotation").get<std::vector<double>>();
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
  double y_lo = 1e9, y_hi = -1e9;
  for (const auto& child : root.at("children")) {
    const auto& node = j.at("nodes").at(child.get<size_t>());
    const auto& prim = j.at("meshes").at(node.at("mesh").get<size_t>()).at("primitives").at(0);
    const auto& acc = j.at("accessors").at(prim.at("attributes").at("POSITION").get<size_t>());
    const auto lo = acc.at("min").get<std::vector<double>>(), hi = acc.at("max").get<std::vector<double>>();
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner(c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]);
      const double y = (R * corner).y();
      y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
    }
  }
  EXPECT_NEAR(y_hi, p.traits.height, 1e-4) << "the top of the plant at +Y = its height";
  EXPECT_NEAR(y_lo, p.model.mesh.bounds().min().z(), 1e-4) << "the pot's bottom at the lowest Y";
  // A tall box as a y-up tool writes it (1 m along +Y, no node transform) is read standing: 1 m along +z.
  const float v[] = {0, 0, 0, 0.1f, 0, 0, 0, 1, 0};
  test::writeBytes(dir / "tall.bin", std::string(reinterpret_cast<const char*>(v), sizeof v));
  test::writeBytes(dir / "tall.gltf", R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "buffers": [{"uri": "tall.bin", "byteLength": 36}], "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [0.1,1,0]}]})");
  const auto box = loadSurfaceModel(dir / "tall.gltf").mesh.bounds();
  EXPECT_NEAR(box.max().z() - box.min().z(), 1.0, 1e-6);
  EXPECT_NEAR(box.max().z(), 1.0, 1e-6);
}

TEST(PlantAssets, EveryShippedPlantLoadsStandingAndMatchesItsGenerator) {
  // assets/plants/ is written by scripts/make_plant_assets.sh: species, seed 1.
  for (const std::string species : {"sugarcane", "maize", "sorghum", "pepper"}) {
    const std::string base = std::string(PLANTREC_SOURCE_DIR) + "/assets/plants/" + species;
    const SurfaceModel m = loadSurfaceModel(base + ".glb");
    const PlantTraits t = readTraitsJson(base + ".traits.json");
    EXPECT_NEAR(m.mesh.bounds().max().z(), t.height, 1e-4) << species << ": height along +z";
    const auto g = generatePlant(plantSpecies(species), 1);
    EXPECT_EQ(m.mesh.triangles.size(), g.model.mesh.triangles.size()) << species << ": regenerate with scripts/make_plant_assets.sh";
    EXPECT_NEAR(t.height, g.traits.height, 1e-9) << species;
  }
}
