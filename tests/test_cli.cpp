// cli/: the plantrec command as a user runs it.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <set>
#include <sstream>

#include "capture/atomic_file.hpp"
#include "capture/image_io.hpp"
#include "capture/ply_io.hpp"
#include "capture/scan.hpp"
#include "test_support.hpp"

using namespace plantrec;
namespace fs = std::filesystem;

TEST(Cli, HelpListsTheCommands) {
  const auto r = test::runPlantrec("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("info"), std::string::npos);
  EXPECT_NE(r.output.find("cloud"), std::string::npos);
}

TEST(Cli, InfoDescribesTheRedwoodFolder) {
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) GTEST_SKIP() << "shared data absent";
  const auto r = test::runPlantrec("info '" + data.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("layout       open3d"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("frames       5"), std::string::npos);
  EXPECT_NE(r.output.find("640x480"), std::string::npos);
  EXPECT_NE(r.output.find("ground truth 5 poses"), std::string::npos);
  EXPECT_NE(r.output.find("range offset none"), std::string::npos) << r.output;
  const auto calibrated = test::runPlantrec("info '" + data.string() + "' --range-offset -2.5");
  ASSERT_EQ(calibrated.exit_code, 0) << calibrated.output;
  EXPECT_NE(calibrated.output.find("range offset -2.5 mm along each ray"), std::string::npos) << calibrated.output;
}

TEST(Cli, CloudWritesABinaryPlyWithColourAndNormals) {
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) GTEST_SKIP() << "shared data absent";
  test::TempDir dir("cli-cloud");
  const auto r = test::runPlantrec("cloud '" + data.string() + "' --frame 2 --voxel 0.01 -o '" +
                                   (dir / "f2.ply").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const PointCloud c = readPlyCloud(dir / "f2.ply");
  EXPECT_GT(c.size(), 1000u);
  EXPECT_TRUE(c.hasColors());
  EXPECT_TRUE(c.hasNormals());
}

TEST(Cli, BadInputExitsNonZeroWithAMessageNamingTheProblem) {
  auto r = test::runPlantrec("info /no/such/scan");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("/no/such/scan: scan folder does not exist"), std::string::npos) << r.output;
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) return;
  r = test::runPlantrec("cloud '" + data.string() + "' --frame 7 -o /tmp/never.ply");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--frame 7 does not exist"), std::string::npos) << r.output;
  r = test::runPlantrec("cloud '" + data.string() + "' --crop 1,2,x -o /tmp/never.ply");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--crop"), std::string::npos) << r.output;
  r = test::runPlantrec("cloud '" + data.string() + "' --min-depth 15 -o /tmp/never.ply");  // nothing that far
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no points left"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists("/tmp/never.ply"));
  r = test::runPlantrec("info '" + data.string() + "' --range-offset 70");  // mm: 7 cm is no calibration
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--range-offset"), std::string::npos) << r.output;
  r = test::runPlantrec("frobnicate");
  EXPECT_NE(r.exit_code, 0);
}

TEST(Cli, EvaluateWithOnlyATrueTrajectoryReportsTheTrajectory) {
  // Redwood's ground truth is a trajectory, no surface: the poses are still evaluated.
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) GTEST_SKIP() << "shared data absent";
  test::TempDir out("cli-evaluate");
  fs::copy_file(data / "trajectory.log", out / "trajectory.log");  // the truth itself as the estimate
  const auto r = test::runPlantrec("evaluate '" + out.path().string() + "' --truth '" + data.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ATE 0.00 mm"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("trajectory only"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "report.json"));
}

TEST(Cli, StatsOfTheRedwoodFolderAndAGreenhouseScanAsJson) {
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) GTEST_SKIP() << "shared data absent";
  auto r = test::runPlantrec("stats '" + data.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* key : {"\"valid_share\"", "\"local_noise_mm\"", "\"0.8-1.5\"", "\"2.5-3.5\"", "\"discontinuity_share\"",
                          "\"flying_share\"", "\"isolated_share\""})
    EXPECT_NE(r.output.find(key), std::string::npos) << key << "\n" << r.output;
  // A simulated daylight greenhouse speckles: isolated pixels well over the indoor scan's.
  test::TempDir dir("cli-stats");
  const std::string sim = "simulate --species pepper --scene greenhouse --views 2 --rings 0.61 --radius 1.1 --look-at 0.3 -o ";
  ASSERT_EQ(test::runPlantrec(sim + "'" + (dir / "day").string() + "' --ambient daylight").exit_code, 0);
  r = test::runPlantrec("stats '" + (dir / "day").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("isolated valid pixels"), std::string::npos) << r.output;
  // The fit writes a preset that simulate takes; the output may not be inside the scan.
  r = test::runPlantrec("stats '" + (dir / "day").string() + "' --fit-sensor '" + (dir / "day" / "p.json").string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("inside the input"), std::string::npos) << r.output;
  r = test::runPlantrec("stats '" + (dir / "day").string() + "' --fit-sensor '" + (dir / "fit.json").string() +
                        "' --fit-evaluations 6 --fit-views 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fitted simulation"), std::string::npos) << r.output;
  ASSERT_EQ(test::runPlantrec(sim + "'" + (dir / "fitted").string() + "' --sensor '" + (dir / "fit.json").string() + "'").exit_code, 0);
}

namespace {
// A depth frame as a NumPy .npy array of float32 millimetres, as Python capture scripts save it.
void writeNpyFloatMillimetres(const fs::path& path, const cv::Mat& depth16) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(depth16.rows) + ", " +
                       std::to_string(depth16.cols) + "), }";
  while ((10 + header.size() + 1) % 64) header += ' ';
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += char(header.size() & 0xff), bytes += char(header.size() >> 8), bytes += header;
  for (int v = 0; v < depth16.rows; ++v)
    for (int u = 0; u < depth16.cols; ++u) {
      const float mm = depth16.at<uint16_t>(v, u);
      bytes.append(reinterpret_cast<const char*>(&mm), 4);
    }
  test::writeBytes(path, bytes);
}

// depth/ and color/ of a simulated scan, renamed as a capture script would name them, nothing else.
fs::path bareFolder(const fs::path& scan, const fs::path& out, bool npy) {
  fs::create_directories(out / "depth");
  fs::create_directories(out / "color");
  const Scan s = openScan(scan);
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const std::string name = "frame_" + std::to_string(i);
    if (npy) writeNpyFloatMillimetres(out / "depth" / (name + ".npy"), readDepthImage(s.frames[i].depth));
    else fs::copy_file(s.frames[i].depth, out / "depth" / (name + ".png"));
    fs::copy_file(s.frames[i].color, out / "color" / (name + s.frames[i].color.extension().string()));
  }
  return out;
}
}  // namespace

TEST(Cli, AFolderOfOnesOwnFramesGoesThroughInitScanToAReconstruction) {
  test::TempDir dir("cli-init");
  ASSERT_EQ(test::runPlantrec("simulate --views 8 --rings 0.8 -o '" + (dir / "sim").string() + "'").exit_code, 0);
  const fs::path bare = bareFolder(dir / "sim", dir / "bare", false);
  auto r = test::runPlantrec("info '" + bare.string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("plantrec init-scan"), std::string::npos) << "the missing-intrinsics error names the command\n" << r.output;
  r = test::runPlantrec("init-scan '" + bare.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not a calibration"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("raw 1920x1080"), std::string::npos) << r.output;
  r = test::runPlantrec("init-scan '" + bare.string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_EQ(openScan(bare).frames.size(), 8u);
  r = test::runPlantrec("reconstruct '" + bare.string() + "' -o '" + (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("views          8, registered 8"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "mesh.ply"));
}

TEST(Cli, NpyDepthFramesReadAsTheirPngTwins) {
  test::TempDir dir("cli-npy");
  ASSERT_EQ(test::runPlantrec("simulate --views 2 --rings 0.8 --registered-color -o '" + (dir / "sim").string() + "'").exit_code, 0);
  const fs::path bare = bareFolder(dir / "sim", dir / "bare", true);
  // Without scan.json or camera_intrinsic.json, --intrinsics serves as the folder's camera.
  auto r = test::runPlantrec("info '" + bare.string() + "' --intrinsics 366.7,366,254,206,512,424");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fx 366.700"), std::string::npos) << r.output;
  r = test::runPlantrec("init-scan '" + bare.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("registered to the depth image"), std::string::npos) << r.output;
  const Scan png = openScan(dir / "sim"), npy = openScan(bare);
  for (size_t i = 0; i < 2; ++i)
    EXPECT_EQ(cv::countNonZero(loadFrame(png, i).depth != loadFrame(npy, i).depth), 0) << "frame " << i;
  test::writeBytes(bare / "depth" / "frame_0.npy", std::string("\x93NUMPY\x01\x00\x20\x00{'descr': '<f4', 'shape': (424, 512)}", 44));
  r = test::runPlantrec("cloud '" + bare.string() + "' --frame 0 -o '" + (dir / "c.ply").string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("frame_0.npy"), std::string::npos) << r.output;
}

TEST(Cli, APlyPlantFromAYUpCentimetreToolIsSimulatedStanding) {
  test::TempDir dir("cli-up");
  ASSERT_EQ(test::runPlantrec("plant --species maize --seed 3 -o '" + (dir / "m.ply").string() + "'").exit_code, 0);
  TriangleMesh mesh = readPlyMesh(dir / "m.ply");
  const Eigen::AlignedBox3f original = mesh.bounds();
  // As a y-up tool in centimetres would write it: (x, y, z) m -> (x, z, -y) cm.
  Eigen::Isometry3d to_tool = Eigen::Isometry3d::Identity();
  to_tool.linear() = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  mesh.transform(to_tool);
  for (auto& v : mesh.vertices) v *= 100.0f;
  writePlyMesh(dir / "tool.ply", mesh);
  auto r = test::runPlantrec("simulate --plant '" + (dir / "tool.ply").string() + "' --up y --units cm --views 1 --rings 0.8 -o '" +
                             (dir / "s").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Eigen::AlignedBox3f back = readPlyMesh(dir / "s" / "groundtruth" / "mesh.ply").bounds();
  EXPECT_TRUE(back.min().isApprox(original.min(), 1e-4f)) << back.min().transpose() << " vs " << original.min().transpose();
  EXPECT_TRUE(back.max().isApprox(original.max(), 1e-4f)) << back.max().transpose() << " vs " << original.max().transpose();
  r = test::runPlantrec("simulate --plant '" + (dir / "s" / "groundtruth" / "mesh.glb").string() + "' --up y -o '" + (dir / "t").string() + "'");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("glTF files are +Y up"), std::string::npos) << r.output;
}

TEST(Cli, TheReportRecordsTheRunAndEvaluateKeepsTheCeiling) {
  test::TempDir dir("cli-report");
  ASSERT_EQ(test::runPlantrec("simulate --views 6 --rings 0.8 -o '" + (dir / "s").string() + "'").exit_code, 0);
  auto r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "o").string() + "' --seed 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string report = readFileBytes(dir / "o" / "report.json");
  for (const char* key : {"\"command_line\"", "\"version\"", "\"--seed\"", "\"options\"", "\"frame\"", "\"up_from\"",
                          "\"inlier_rmse_mm\"", "\"ceiling_cloud\""})
    EXPECT_NE(report.find(key), std::string::npos) << key;
  EXPECT_EQ(report.find("\"inlier_rmse\""), std::string::npos) << "lengths carry their unit";
  r = test::runPlantrec("evaluate '" + (dir / "o").string() + "' --truth '" + (dir / "s" / "groundtruth").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string after = readFileBytes(dir / "o" / "report.json");
  EXPECT_NE(after.find("\"ceiling_cloud\""), std::string::npos) << "evaluate dropped the ceiling";
  EXPECT_NE(after.find("\"command_line\""), std::string::npos);
  // The traits came with the reconstruction; `traits` measures the folder again, beside the truth.
  const std::string traits = readFileBytes(dir / "o" / "traits.json");
  for (const char* key : {"\"height_m\"", "\"height_top10_m\"", "\"stem_diameter_m\"", "\"leaf_count\"", "\"leaves\"",
                          "\"leaf_area_m2\"", "\"projected_area_m2\"", "\"convex_hull_volume_m3\"", "\"bounding_box_m\""})
    EXPECT_NE(traits.find(key), std::string::npos) << key;
  EXPECT_TRUE(fs::exists(dir / "o" / "organs.ply"));
  r = test::runPlantrec("traits '" + (dir / "o").string() + "' -o '" + (dir / "again.json").string() + "' --truth '" +
                        (dir / "s" / "groundtruth" / "traits.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("against the truth"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "again.json"));
  EXPECT_TRUE(fs::exists(dir / "organs.ply"));
}

TEST(Cli, ASparseScanIsToldWhatTheMeshMissesAndTheFilesSayTheirFrameAndUnits) {
  // Four views 90 degrees apart register on a clean scan, but most of the plant is seen once:
  // the summary says how much, and advises; the PLY headers carry units and frame.
  test::TempDir dir("cli-sparse");
  ASSERT_EQ(test::runPlantrec("simulate --views 4 --rings 0.8 -o '" + (dir / "s").string() + "'").exit_code, 0);
  const auto r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "o").string() +
                                    "' --no-ceiling --range-offset -2.5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("range offset   -2.5 mm along each ray"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("of the surface seen by one view only"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("advice"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("neighbours     about 90 deg apart"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("depth noise    "), std::string::npos) << r.output;
  const std::string report = readFileBytes(dir / "o" / "report.json");
  for (const char* key : {"\"surface_seen_once_share\"", "\"dropped_views\"", "\"advice\"", "\"rejected_pairs\"", "\"cause\""})
    EXPECT_NE(report.find(key), std::string::npos) << key;
  // Each view's measured depth noise: a clean (indoor) Kinect v2 about 1.3 m away, 1-3 mm.
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(report).at("range_offset_mm").get<double>(), -2.5);
  const nlohmann::json noise = nlohmann::json::parse(report).at("depth_noise_mm");
  ASSERT_EQ(noise.size(), 4u) << noise.dump();
  for (const auto& z : noise) {
    ASSERT_TRUE(z.is_number()) << noise.dump();
    EXPECT_GT(z.get<double>(), 1.0);
    EXPECT_LT(z.get<double>(), 3.0);
  }
  for (const char* file : {"mesh.ply", "cloud.ply"}) {
    const std::string ply = readFileBytes(dir / "o" / file).substr(0, 400);
    EXPECT_NE(ply.find("comment units: metres"), std::string::npos) << file;
    EXPECT_NE(ply.find("comment frame: plant"), std::string::npos) << file;
  }
}

TEST(Cli, ACloudOfADaylightFrameIsSmoothedAsReconstructSmoothsIt) {
  test::TempDir dir("cli-cloud-smooth");
  ASSERT_EQ(test::runPlantrec("simulate --views 1 --rings 0.8 --scene greenhouse --ambient daylight -o '" + (dir / "s").string() + "'")
                .exit_code,
            0);
  auto r = test::runPlantrec("cloud '" + (dir / "s").string() + "' --frame 0 -o '" + (dir / "a.ply").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(": smoothed (--depth-smoothing)"), std::string::npos) << r.output;
  r = test::runPlantrec("cloud '" + (dir / "s").string() + "' --frame 0 --depth-smoothing 0 -o '" + (dir / "b.ply").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(": not smoothed"), std::string::npos) << r.output;
  EXPECT_NE(readPlyCloud(dir / "a.ply").points, readPlyCloud(dir / "b.ply").points);
}

TEST(Cli, TheCropBoxKeepsOnlyTheModelInsideItAndTheReportSaysHowMuch) {
  test::TempDir dir("cli-crop");
  ASSERT_EQ(test::runPlantrec("simulate --views 4 --rings 0.8 -o '" + (dir / "s").string() + "'").exit_code, 0);
  auto r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "o").string() +
                             "' --no-ceiling --crop -1,-1,0.3,1,1,3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("crop           kept"), std::string::npos) << r.output;
  const nlohmann::json crop = nlohmann::json::parse(readFileBytes(dir / "o" / "report.json")).at("crop");
  EXPECT_TRUE(crop.at("applied").get<bool>());
  EXPECT_LT(crop.at("points_kept").get<size_t>(), crop.at("points_in").get<size_t>()) << "the pot and the stem's foot go";
  EXPECT_GT(crop.at("points_kept").get<size_t>(), crop.at("points_in").get<size_t>() / 4) << "the leaves stay";
  const PointCloud cloud = readPlyCloud(dir / "o" / "cloud.ply");
  ASSERT_FALSE(cloud.empty());
  for (const auto& p : cloud.points) ASSERT_GE(p.z(), 0.3f);
  // A box inside out is refused before any work, naming the flag.
  r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "o2").string() + "' --crop 1,-1,0,-1,1,1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--crop"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o2" / "report.json"));
}

TEST(Cli, TheReportSaysHowGreenTheModelIsAndWarnsWhenItIsBarelyGreen) {
  test::TempDir dir("cli-green");
  ASSERT_EQ(test::runPlantrec("simulate --views 4 --rings 0.8 -o '" + (dir / "s").string() + "'").exit_code, 0);
  auto green = [&](const char* out) {
    return nlohmann::json::parse(readFileBytes(dir / out / "report.json")).at("green_share").get<double>();
  };
  auto r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "o").string() + "' --no-ceiling");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("plant-green (excess green)"), std::string::npos) << r.output;
  EXPECT_GT(green("o"), 0.25) << "a sugarcane with its pot";
  EXPECT_EQ(r.output.find("barely green"), std::string::npos) << r.output;
  // Cropped to the terracotta pot below its rim, the model holds no plant, and the report says so.
  r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "pot").string() +
                        "' --no-ceiling --crop -0.5,-0.5,0,0.5,0.5,0.18");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_LT(green("pot"), 0.05);
  EXPECT_NE(r.output.find("warning        the model is barely green"), std::string::npos) << r.output;
}

TEST(Cli, AFailedReconstructionListsExactlyTheFilesItWrote) {
  // A potted pepper, 4 views 90 degrees apart in a daylight greenhouse, its depth not smoothed:
  // its views are left out (the pot's turn is free; measured, 1 of 4 registered: no model, exit
  // status 3; smoothed, 3 of 4 register), so there is no mesh — and the summary must not claim one.
  test::TempDir dir("cli-failed");
  ASSERT_EQ(test::runPlantrec("simulate --species pepper --scene greenhouse --ambient daylight --views 4 --rings 0.85 "
                              "--radius 1.1 --look-at 0.3 -o '" + (dir / "s").string() + "'").exit_code, 0);
  const auto r = test::runPlantrec("reconstruct '" + (dir / "s").string() + "' -o '" + (dir / "o").string() +
                                   "' --no-ceiling --depth-smoothing 0");
  ASSERT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("left out"), std::string::npos) << r.output;
  const std::string key = "wrote " + (dir / "o").string() + "/{";
  const size_t at = r.output.find(key);
  ASSERT_NE(at, std::string::npos) << r.output;
  const size_t end = r.output.find('}', at);
  std::set<std::string> listed, on_disk;
  std::stringstream list(r.output.substr(at + key.size(), end - at - key.size()));
  for (std::string name; std::getline(list, name, ',');) listed.insert(name.substr(name.find_first_not_of(' ')));
  for (const auto& e : fs::directory_iterator(dir / "o")) on_disk.insert(e.path().filename().string());
  EXPECT_EQ(listed, on_disk);
}
