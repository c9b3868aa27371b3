// sim/scan_simulation: a simulated recording is a scan folder capture/ reads, with ground truth.
#include <gtest/gtest.h>

#include "capture/depth_to_cloud.hpp"
#include "capture/scan.hpp"
#include "capture/trajectory.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"
#include "sim/surroundings.hpp"
#include "test_support.hpp"

using namespace plantrec;
namespace fs = std::filesystem;

TEST(ScanSimulation, TheFolderItWritesIsReadBackWithTheSameIntrinsicsAndPoses) {
  test::TempDir dir("simscan");
  const auto plant = generatePlant(plantSpecies("sugarcane"), 3);
  ScanSimulationOptions o;
  OrbitPlan orbit;
  orbit.views_per_ring = 4;
  orbit.ring_heights = {0.7};
  o.orbit = orbit;
  o.write_known_poses = true;
  const Scan written = simulateScan(plant.model, &plant.traits, o, dir.path());
  const Scan s = openScan(dir.path());
  EXPECT_EQ(s.layout, ScanLayout::Native);
  ASSERT_EQ(s.frames.size(), 4u);
  EXPECT_DOUBLE_EQ(s.depth_intrinsics.fx, o.sensor.depth.fx);
  EXPECT_DOUBLE_EQ(s.depth_intrinsics.distortion.k1, o.sensor.depth.distortion.k1);
  EXPECT_DOUBLE_EQ(s.color_intrinsics.fx, o.sensor.color.fx);
  EXPECT_FALSE(s.color_registered);
  EXPECT_TRUE(s.T_depth_color.isApprox(o.sensor.T_color_depth.inverse(), 1e-9));
  ASSERT_TRUE(s.hasTruthPoses());
  ASSERT_TRUE(s.hasKnownPoses());
  const auto planned = planOrbit(orbit, o.seed);
  for (size_t i = 0; i < 4; ++i) EXPECT_TRUE(s.frames[i].T_world_cam_truth->isApprox(planned[i], 1e-9));
  EXPECT_TRUE(fs::exists(dir / "groundtruth/mesh.glb"));
  EXPECT_TRUE(fs::exists(dir / "groundtruth/mesh.ply"));
  EXPECT_TRUE(fs::exists(dir / "groundtruth/traits.json"));
  EXPECT_TRUE(fs::exists(dir / "groundtruth/depth/000003.png"));
  // The frames, lifted into the world with the true poses, lie on the plant and its pot.
  const Frame f = loadFrame(s, 1);
  EXPECT_EQ(f.color.cols, 1920);
  DepthToCloudOptions d;
  d.max_depth = 1.8;
  PointCloud c = depthToCloud(f, s, d);
  c.transform(*s.frames[1].T_world_cam_truth);
  const float floor_z = plant.model.mesh.bounds().min().z();
  std::vector<size_t> above_floor;
  for (size_t i = 0; i < c.size(); ++i)
    if (c.points[i].z() > floor_z + 0.01f) above_floor.push_back(i);
  c = c.select(above_floor);
  ASSERT_GT(c.size(), 5000u);
  const PointCloud surface = plant.model.mesh.samplePoints(400000, 1);
  EXPECT_LT(test::medianNearestDistance(c, surface), 0.004);
  size_t coloured = 0;
  for (const auto& rgb : c.colors) coloured += rgb.g > rgb.b;
  EXPECT_GT(coloured, c.size() / 2) << "plant and pot points take their colour from the colour camera";
}

TEST(ScanSimulation, TurntableScansRotateThePlantBeforeAFixedCameraAndTheTruthIsInThePlantFrame) {
  test::TempDir dir("turn");
  const auto plant = generatePlant(plantSpecies("maize"), 1);
  ScanSimulationOptions o;
  TurntablePlan t;
  t.steps = 4;
  o.turntable = t;
  o.surroundings = Surroundings::Clutter;
  o.registered_color = true;
  simulateScan(plant.model, &plant.traits, o, dir.path());
  const Scan s = openScan(dir.path());
  ASSERT_EQ(s.frames.size(), 4u);
  EXPECT_TRUE(s.color_registered);
  EXPECT_EQ(loadFrame(s, 0).color.cols, 512);
  // The camera stands still in the room, so in the plant's frame it goes round.
  const double angle = Eigen::AngleAxisd(s.frames[1].T_world_cam_truth->rotation().transpose() *
                                         s.frames[0].T_world_cam_truth->rotation()).angle();
  EXPECT_NEAR(angle, M_PI / 2, 1e-6);
  // And the static background does not move between the frames: a clutter box stays put.
  const Frame f0 = loadFrame(s, 0), f2 = loadFrame(s, 2);
  int same = 0, valid = 0;
  for (int v = 0; v < 424; ++v)
    for (int u = 0; u < 50; ++u) {  // the left margin of the image: background only
      const int a = f0.depth.at<uint16_t>(v, u), b = f2.depth.at<uint16_t>(v, u);
      if (a && b) ++valid, same += std::abs(a - b) < 15;
    }
  EXPECT_GT(valid, 1000);
  EXPECT_GT(same, 0.9 * valid);
}

TEST(ScanSimulation, ACameraInsideTheMeshOrLookingAwayIsAClearError) {
  test::TempDir dir("badsim");
  SurfaceModel blob;
  blob.addPart("blob", makeBox({-0.2, -0.2, 0}, {0.2, 0.2, 0.8}), {});
  ScanSimulationOptions o;
  OrbitPlan inside;
  inside.radius = 0.05;
  inside.ring_heights = {0.4};
  inside.views_per_ring = 2;
  o.orbit = inside;
  try {
    simulateScan(blob, nullptr, o, dir / "a");
    FAIL() << "a camera inside the mesh was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sees almost none of the plant"), std::string::npos) << e.what();
  }
  OrbitPlan away;
  away.views_per_ring = 2;
  away.look_at = Eigen::Vector3d(0, 0, 30);  // looking up into the sky
  o.orbit = away;
  EXPECT_THROW(simulateScan(blob, nullptr, o, dir / "b"), std::runtime_error);
  o.orbit.reset();
  EXPECT_THROW(simulateScan(blob, nullptr, o, dir / "c"), std::invalid_argument) << "no plan at all";
}

TEST(SensorPreset, TheShippedKinectPresetIsTheDefaultModelAndBadPresetsNameTheFile) {
  const fs::path preset = fs::path(PLANTREC_SOURCE_DIR) / "assets/sensors/kinect_v2.json";
  const TofSensorModel m = readSensorPreset(preset);
  const TofSensorModel d;
  EXPECT_DOUBLE_EQ(m.depth.fx, d.depth.fx);
  EXPECT_DOUBLE_EQ(m.axial_noise[2], d.axial_noise[2]);
  EXPECT_DOUBLE_EQ(m.max_depth, 4.5);
  test::TempDir dir("preset");
  test::writeBytes(dir / "bad.json", R"({"min_depth": 3, "max_depth": 1})");
  try {
    readSensorPreset(dir / "bad.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("min_depth"), std::string::npos);
  }
  test::writeBytes(dir / "neg.json", R"({"depth": {"fx": -3}})");
  EXPECT_THROW(readSensorPreset(dir / "neg.json"), std::runtime_error);
  test::writeBytes(dir / "cut.json", R"({"depth": {"fx": )");
  EXPECT_THROW(readSensorPreset(dir / "cut.json"), std::runtime_error);
}
