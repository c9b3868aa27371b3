// capture/scan: the three folder layouts, depth to cloud, and bad input.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "capture/atomic_file.hpp"
#include "capture/depth_to_cloud.hpp"
#include "capture/image_io.hpp"
#include "capture/scan.hpp"
#include "capture/trajectory.hpp"
#include "test_support.hpp"

using namespace plantrec;
using plantrec::test::TempDir;
namespace fs = std::filesystem;

namespace {

CameraIntrinsics smallCamera() {
  CameraIntrinsics K;
  K.width = 64;
  K.height = 48;
  K.fx = K.fy = 50;
  K.cx = 31.5;
  K.cy = 23.5;
  return K;
}

Eigen::Isometry3d poseAt(double x, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, 0.1, -0.2);
  return T;
}

// An Open3D-layout folder with `n` frames of a plane at 1.5 m, colour registered.
void writeOpen3DFolder(const fs::path& dir, int n, bool with_trajectory = true) {
  const auto K = smallCamera();
  fs::create_directories(dir / "depth");
  fs::create_directories(dir / "color");
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%05d", i);
    writeImageAtomic(dir / "depth" / (std::string(name) + ".png"), test::planeDepth(K, 1.5));
    writeImageAtomic(dir / "color" / (std::string(name) + ".jpg"), cv::Mat(K.height, K.width, CV_8UC3, cv::Scalar(10, 200, 30)));
    poses.push_back(poseAt(0.1 * i, 0.05 * i));
  }
  std::ofstream(dir / "camera_intrinsic.json")
      << R"({"width": 64, "height": 48, "intrinsic_matrix": [50, 0, 0, 0, 50, 0, 31.5, 23.5, 1]})";
  if (with_trajectory) writeRedwoodLog(dir / "trajectory.log", poses);
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(NativeScan, WhatTheWriterWritesIsReadBackWithTheSameIntrinsicsPosesAndPixels) {
  TempDir dir("native");
  Scan meta;
  meta.sensor = "kinect_v2";
  meta.depth_intrinsics = kinectV2DepthIntrinsics();
  meta.color_intrinsics = kinectV2ColorIntrinsics();
  meta.color_registered = false;
  meta.T_depth_color = kinectV2T_color_depth().inverse();
  meta.min_depth = 0.5;
  meta.max_depth = 4.5;
  ScanWriter writer(dir.path(), meta, ".png");
  const cv::Mat depth = test::planeDepth(meta.depth_intrinsics, 1.2, 0.3);
  for (int i = 0; i < 3; ++i) {
    Frame f;
    f.index = i;
    f.timestamp = i / 30.0;
    f.depth = depth;
    f.color = cv::Mat(1080, 1920, CV_8UC3, cv::Scalar(i, 2 * i, 3 * i));
    f.T_world_cam = poseAt(i, 0.3 * i);
    writer.add(f);
  }
  const Scan back = writer.finish();
  EXPECT_EQ(openScan(dir.path()).layout, ScanLayout::Native);
  ASSERT_EQ(back.frames.size(), 3u);
  EXPECT_EQ(back.sensor, "kinect_v2");
  EXPECT_DOUBLE_EQ(back.depth_intrinsics.fx, meta.depth_intrinsics.fx);
  EXPECT_DOUBLE_EQ(back.depth_intrinsics.distortion.k2, meta.depth_intrinsics.distortion.k2);
  EXPECT_DOUBLE_EQ(back.color_intrinsics.cx, meta.color_intrinsics.cx);
  EXPECT_FALSE(back.color_registered);
  EXPECT_TRUE(back.T_depth_color.isApprox(meta.T_depth_color, 1e-12));
  ASSERT_TRUE(back.hasKnownPoses());
  EXPECT_TRUE(back.frames[2].T_world_cam_known->isApprox(poseAt(2, 0.6), 1e-9));
  const Frame f = loadFrame(back, 1);
  EXPECT_EQ(cv::countNonZero(f.depth != depth), 0);
  EXPECT_EQ(f.color.at<cv::Vec3b>(5, 5), cv::Vec3b(1, 2, 3));
  EXPECT_NEAR(f.timestamp, 1 / 30.0, 1e-12);
}

TEST(NativeScan, TheRangeOffsetIsReadFromScanJsonReplacedByTheCallerAndRefusedWhenAbsurd) {
  TempDir dir("offset");
  Scan meta;
  meta.depth_intrinsics = smallCamera();
  meta.range_offset = -0.0025;
  ScanWriter writer(dir.path(), meta);
  Frame f;
  f.depth = test::planeDepth(meta.depth_intrinsics, 1.0);
  writer.add(f);
  EXPECT_DOUBLE_EQ(writer.finish().range_offset, -0.0025);
  ScanOpenOptions o;
  o.range_offset = 0.001;
  EXPECT_DOUBLE_EQ(openScan(dir.path(), o).range_offset, 0.001);
  o.range_offset = 0.2;  // 20 cm: metres given as millimetres' worth, not a calibration
  const std::string e = errorOf([&] { openScan(dir.path(), o); });
  EXPECT_NE(e.find("range offset"), std::string::npos) << e;
  EXPECT_NE(e.find(dir.path().string()), std::string::npos) << "the error names the scan: " << e;
}

TEST(NativeScan, MirroredImagesAreUnmirroredOnLoad) {
  TempDir dir("mirror");
  Scan meta;
  meta.depth_intrinsics = smallCamera();
  meta.mirrored = true;
  ScanWriter writer(dir.path(), meta);
  Frame f;
  f.depth = cv::Mat::zeros(48, 64, CV_16UC1);
  f.depth.at<uint16_t>(10, 0) = 1000;  // stored at the left edge
  writer.add(f);
  const Scan s = writer.finish();
  EXPECT_TRUE(s.mirrored);
  EXPECT_EQ(loadFrame(s, 0).depth.at<uint16_t>(10, 63), 1000);
}

TEST(Open3DScan, FramesIntrinsicsAndGroundTruthAreRead) {
  TempDir dir("o3d");
  writeOpen3DFolder(dir.path(), 3);
  const Scan s = openScan(dir.path());
  EXPECT_EQ(s.layout, ScanLayout::Open3D);
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(s.depth_intrinsics.cx, 31.5);
  EXPECT_TRUE(s.hasTruthPoses());
  EXPECT_FALSE(s.hasKnownPoses()) << "Redwood trajectories are ground truth, not inputs";
  EXPECT_TRUE(s.frames[2].T_world_cam_truth->isApprox(poseAt(0.2, 0.1), 1e-9));
  const PointCloud c = depthToCloud(loadFrame(s, 0), s);
  EXPECT_EQ(c.size(), size_t(64 * 48));
  ASSERT_TRUE(c.hasColors());
  EXPECT_NEAR(c.colors[100].g, 200, 3);
}

TEST(TumScan, DepthIsScaledBy5000AndColourAndPosesMatchByNearestTimestamp) {
  TempDir dir("tum");
  const auto K = smallCamera();
  cv::Mat depth(K.height, K.width, CV_16UC1, cv::Scalar(5000 * 2));  // 2 m at scale 5000
  fs::create_directories(dir / "depth");
  fs::create_directories(dir / "rgb");
  writeImageAtomic(dir / "depth/1.000.png", depth);
  writeImageAtomic(dir / "depth/2.000.png", depth);
  writeImageAtomic(dir / "rgb/1.010.png", cv::Mat(K.height, K.width, CV_8UC3, cv::Scalar(1, 1, 1)));
  writeImageAtomic(dir / "rgb/2.005.png", cv::Mat(K.height, K.width, CV_8UC3, cv::Scalar(2, 2, 2)));
  std::ofstream(dir / "depth.txt") << "# depth\n1.000 depth/1.000.png\n2.000 depth/2.000.png\n";
  std::ofstream(dir / "rgb.txt") << "# rgb\n2.005 rgb/2.005.png\n1.010 rgb/1.010.png\n";
  std::ofstream(dir / "groundtruth.txt") << "# gt\n1.001 1 2 3 0 0 0 1\n1.999 4 5 6 0 0 0.7071068 0.7071068\n";
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("intrinsics"), std::string::npos)
      << "a TUM folder without intrinsics must say so";
  ScanOpenOptions o;
  o.intrinsics = K;
  const Scan s = openScan(dir.path(), o);
  EXPECT_EQ(s.layout, ScanLayout::Tum);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.frames[1].color.filename(), "2.005.png");
  ASSERT_TRUE(s.hasTruthPoses());
  EXPECT_NEAR(s.frames[1].T_world_cam_truth->translation().x(), 4, 1e-12);
  const PointCloud c = depthToCloud(loadFrame(s, 1), s);
  ASSERT_FALSE(c.empty());
  EXPECT_NEAR(c.points[0].z(), 2.0, 1e-6);
  EXPECT_EQ(c.colors[0].r, 2);
}

TEST(DepthToCloud, RangeLimitsAndOrganizedOutput) {
  TempDir dir("range");
  writeOpen3DFolder(dir.path(), 1, false);
  const Scan s = openScan(dir.path());
  Frame f = loadFrame(s, 0);
  f.depth.at<uint16_t>(0, 0) = 0;
  f.depth.at<uint16_t>(0, 1) = 4000;
  DepthToCloudOptions o;
  o.max_depth = 3.0;
  EXPECT_EQ(depthToCloud(f, s, o).size(), size_t(64 * 48 - 2));
  o.organized = true;
  const PointCloud org = depthToCloud(f, s, o);
  EXPECT_TRUE(org.isOrganized());
  EXPECT_FALSE(org.points[0].allFinite());
  EXPECT_TRUE(org.points[2].allFinite());
}

TEST(DepthToCloud, ARangeOffsetMovesEachPointAlongItsRayByTheOffset) {
  // A tilted plane seen by the Kinect's lens (distortion on): with an offset of -3 mm every point
  // lies on the same ray as without it, 3 mm nearer the camera — at the image's centre and corners.
  Scan s;
  s.depth_intrinsics = kinectV2DepthIntrinsics();
  Frame f;
  f.depth = test::planeDepth(s.depth_intrinsics, 1.2, 0.3);
  DepthToCloudOptions o;
  o.organized = true;
  const PointCloud plain = depthToCloud(f, s, o);
  s.range_offset = -0.003;
  const PointCloud moved = depthToCloud(f, s, o);
  ASSERT_EQ(plain.size(), moved.size());
  size_t checked = 0;
  for (size_t i = 0; i < plain.size(); ++i) {
    if (!plain.points[i].allFinite()) continue;
    const Eigen::Vector3f& p = plain.points[i];
    const Eigen::Vector3f& q = moved.points[i];
    EXPECT_NEAR(q.norm() - p.norm(), -0.003, 1e-5);
    EXPECT_LT(q.normalized().cross(p.normalized()).norm(), 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, size_t(512 * 424 / 2));
}

TEST(DepthToCloud, RawColourIsTakenThroughTheExtrinsicAndOccludedColourIsNotPaintedOn) {
  // A small near box (0.8 m) in front of a wall (2 m): from the colour camera, 52 mm to the
  // side, the box hides a strip of wall that the depth camera sees. That strip gets no colour.
  Scan s;
  s.depth_intrinsics = kinectV2DepthIntrinsics();
  s.depth_intrinsics.distortion = {};
  s.color_intrinsics = kinectV2ColorIntrinsics();
  s.color_registered = false;
  s.T_depth_color = kinectV2T_color_depth().inverse();
  Frame f;
  f.depth = cv::Mat(424, 512, CV_16UC1, cv::Scalar(2000));
  f.depth(cv::Rect(200, 150, 60, 100)).setTo(800);
  f.color = cv::Mat(1080, 1920, CV_8UC3, cv::Scalar(0, 0, 255));  // red everywhere
  const PointCloud c = depthToCloud(f, s);
  ASSERT_TRUE(c.hasColors());
  size_t red_wall = 0, black_wall = 0, red_box = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    // Colour sees 53.8 deg vertically, depth 60 deg: rows near the top and bottom lie outside.
    if (std::abs(c.points[i].y() / c.points[i].z()) > 0.4) continue;
    const bool red = c.colors[i].r == 255;
    if (c.points[i].z() < 1.0) red_box += red;
    else (red ? red_wall : black_wall)++;
  }
  EXPECT_EQ(red_box, size_t(60 * 100)) << "the box faces both cameras";
  // The hidden strip is about 0.052 * (1/0.8 - 1/2) * fx ~ 14 pixels wide, 100 tall.
  EXPECT_GT(black_wall, 800u);
  EXPECT_LT(black_wall, 2500u);
  EXPECT_GT(red_wall, 100000u);
}

TEST(RedwoodLivingroom, PointCountIsTheValidPixelsInRangeAndTruthPosesBringNeighboursTogether) {
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) GTEST_SKIP() << "../shared/data/redwood-livingroom is absent";
  const Scan s = openScan(data);
  ASSERT_EQ(s.layout, ScanLayout::Open3D);
  ASSERT_EQ(s.frames.size(), 5u);
  ASSERT_TRUE(s.hasTruthPoses());
  DepthToCloudOptions o;
  o.min_depth = 0.3;
  o.max_depth = 3.0;
  std::vector<PointCloud> world;
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const Frame f = loadFrame(s, i);
    EXPECT_EQ(f.depth.cols, 640);
    size_t in_range = 0;
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        const double z = f.depthMetres(u, v);
        in_range += f.depth.at<uint16_t>(v, u) != 0 && z >= 0.3 && z <= 3.0;
      }
    PointCloud c = depthToCloud(f, s, o);
    EXPECT_EQ(c.size(), in_range);
    c.transform(*s.frames[i].T_world_cam_truth);
    world.push_back(c);
  }
  for (size_t i = 0; i + 1 < world.size(); ++i)
    EXPECT_LT(test::medianNearestDistance(world[i], world[i + 1]), 0.01) << "frames " << i << " and " << i + 1;
  // And the test can fail: without the poses the frames do not line up as well.
  PointCloud moved = world[1];
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(0.05, 0, 0);
  moved.transform(shift);
  EXPECT_GT(test::medianNearestDistance(world[0], moved), 0.01);
}

// ---- bad input: every case names the file and the problem ----

TEST(ScanBadInput, MissingOrEmptyFolder) {
  EXPECT_NE(errorOf([] { openScan("/nonexistent/scan"); }).find("does not exist"), std::string::npos);
  TempDir dir("empty");
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("not a scan folder"), std::string::npos);
  fs::create_directories(dir / "depth");
  std::ofstream(dir / "camera_intrinsic.json") << R"({"width": 64, "height": 48, "intrinsic_matrix": [50,0,0,0,50,0,31.5,23.5,1]})";
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("no depth images"), std::string::npos);
}

TEST(ScanBadInput, MalformedJsonNamesTheFile) {
  TempDir dir("badjson");
  writeOpen3DFolder(dir.path(), 2);
  std::ofstream(dir / "camera_intrinsic.json") << R"({"width": 64, "height": )";
  const std::string e = errorOf([&] { openScan(dir.path()); });
  EXPECT_NE(e.find("camera_intrinsic.json"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
  std::ofstream(dir / "camera_intrinsic.json") << R"({"width": 64, "height": 48, "intrinsic_matrix": [1, 2]})";
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("9 values"), std::string::npos);
  TempDir native("badnative");
  std::ofstream(native / "scan.json") << R"({"format": "plantrec-scan", "depth": {"width": 512}})";
  const std::string n = errorOf([&] { openScan(native.path()); });
  EXPECT_NE(n.find("scan.json"), std::string::npos) << n;
  // A minimal scan.json: what is missing, by name, and the command that writes a whole one.
  std::ofstream(native / "scan.json")
      << R"({"format": "plantrec-scan", "depth": {"fx": 366, "fy": 366, "cx": 256, "cy": 212, "width": 512, "height": 424}})";
  const std::string m = errorOf([&] { openScan(native.path()); });
  EXPECT_NE(m.find("missing \"frames\""), std::string::npos) << m;
  EXPECT_NE(m.find("plantrec init-scan"), std::string::npos) << m;
  EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
}

TEST(ScanBadInput, TrajectoryWithTheWrongNumberOfPosesOrANonRigidMatrix) {
  TempDir dir("badtraj");
  writeOpen3DFolder(dir.path(), 3);
  writeRedwoodLog(dir / "trajectory.log", {Eigen::Isometry3d::Identity()});
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("has 1 poses but the folder has 3"), std::string::npos);
  std::ofstream(dir / "trajectory.log") << "0 0 1\n2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  std::string e = errorOf([&] { openScan(dir.path()); });
  EXPECT_NE(e.find("not a rotation"), std::string::npos) << e;
  EXPECT_NE(e.find("trajectory.log"), std::string::npos) << e;
  std::ofstream(dir / "trajectory.log") << "0 0 1\nnan 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("NaN"), std::string::npos);
  std::ofstream(dir / "trajectory.log") << "0 0 1\n1 0 0 0\n0 1 0 0\n";
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("cut off"), std::string::npos);
}

TEST(ScanBadInput, DepthImagesOfTheWrongKindAreRefused) {
  TempDir dir("baddepth");
  writeOpen3DFolder(dir.path(), 4, false);
  cv::imwrite((dir / "depth/00000.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(7)));
  cv::imwrite((dir / "depth/00001.png").string(), cv::Mat(48, 64, CV_16UC3, cv::Scalar(7, 7, 7)));
  cv::imwrite((dir / "depth/00002.png").string(), cv::Mat(40, 64, CV_16UC1, cv::Scalar(7)));
  const std::string png = plantrec::readFileBytes(dir / "depth/00003.png");
  test::writeBytes(dir / "depth/00003.png", png.substr(0, png.size() / 2));
  const Scan s = openScan(dir.path());
  std::string e = errorOf([&] { loadFrame(s, 0); });
  EXPECT_NE(e.find("00000.png"), std::string::npos) << e;
  EXPECT_NE(e.find("8-bit"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] { loadFrame(s, 1); }).find("3 channels"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadFrame(s, 2); }).find("64x40"), std::string::npos);
  e = errorOf([&] { loadFrame(s, 3); });
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] { loadFrame(s, 9); }).find("does not exist"), std::string::npos);
}

TEST(ScanBadInput, ColourImagesThatAreTruncatedOrOfAnotherSizeAreRefused) {
  TempDir dir("badcolor");
  writeOpen3DFolder(dir.path(), 2, false);
  const std::string jpg = plantrec::readFileBytes(dir / "color/00000.jpg");
  test::writeBytes(dir / "color/00000.jpg", jpg.substr(0, jpg.size() - 40));
  writeImageAtomic(dir / "color/00001.jpg", cv::Mat(40, 40, CV_8UC3));
  const Scan s = openScan(dir.path());
  std::string e = errorOf([&] { loadFrame(s, 0); });
  EXPECT_NE(e.find("00000.jpg"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  e = errorOf([&] { loadFrame(s, 1); });
  EXPECT_NE(e.find("40x40"), std::string::npos) << e;
  fs::remove(dir / "color/00001.jpg");
  EXPECT_NE(errorOf([&] { openScan(dir.path()); }).find("1 colour images but 2 depth images"), std::string::npos);
}

TEST(ScanBadInput, MissingFilesAndNonImages) {
  TempDir dir("missing");
  writeOpen3DFolder(dir.path(), 2, false);
  const Scan s = openScan(dir.path());
  fs::remove(dir / "depth/00001.png");
  EXPECT_NE(errorOf([&] { loadFrame(s, 1); }).find("missing"), std::string::npos);
  test::writeBytes(dir / "depth/00000.png", "this is not an image");
  EXPECT_NE(errorOf([&] { loadFrame(s, 0); }).find("cannot decode"), std::string::npos);
}
