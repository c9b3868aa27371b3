// capture/preprocess: each stage on constructed input where the right answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "capture/allocator_tuning.hpp"
#include "capture/depth_smoothing.hpp"
#include "capture/excess_green.hpp"
#include "capture/plant_axis.hpp"
#include "capture/preprocess.hpp"
#include "capture/triangle_mesh.hpp"
#include "capture/turntable_axis.hpp"
#include "capture/view_preprocessing.hpp"
#include "test_support.hpp"

using namespace plantrec;

namespace {

// A 1 m x 1 m plane z = 1 sampled every 5 mm, optionally with outliers 5-20 cm off it.
PointCloud noisyPlane(int outliers, unsigned seed = 1) {
  PointCloud c;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, 0.001f);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j) c.points.emplace_back(-0.5f + float(i) * 0.005f, -0.5f + float(j) * 0.005f, 1.0f + noise(rng));
  std::uniform_real_distribution<float> u(-0.5f, 0.5f), off(0.05f, 0.2f);
  for (int k = 0; k < outliers; ++k) c.points.emplace_back(u(rng), u(rng), 1.0f - off(rng));
  return c;
}

// A floor `height` below a camera (y down) from z0 to z1 ahead, `rows` x 100 points 2 cm apart
// across, its noise growing from 3 mm at z0 by `sigma_per_m` per metre, as a daylight floor's does.
PointCloud daylightFloor(unsigned seed, float height, float z0, float z1, float sigma_per_m, int rows) {
  PointCloud c;
  std::mt19937 rng(seed);
  std::normal_distribution<float> unit(0, 1);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < 100; ++j) {
      const float z = z0 + (z1 - z0) * float(i) / float(rows), x = -1.0f + 0.02f * float(j);
      const float sigma = 0.003f + sigma_per_m * (z - z0);
      c.points.emplace_back(x, height + sigma * unit(rng), z);
    }
  return c;
}

}  // namespace

// A 512x424 frame (mm): a wall 1.2 m away on the left half, one 1.5 m away on the right, each
// with Gaussian noise `sigma` m, and a 20x20 hole (no measurement) in the left half.
cv::Mat twoWalls(double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, sigma);
  cv::Mat d(424, 512, CV_16UC1);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) d.at<uint16_t>(v, u) = uint16_t(std::lround(1000 * ((u < 256 ? 1.2 : 1.5) + noise(rng))));
  d(cv::Rect(100, 200, 20, 20)).setTo(0);
  return d;
}

// After keepFreedMemoryForReuse, a 24 MB buffer comes from the heap, not a fresh mapping, and
// stays in the process once freed; a 48 MB one (past glibc's 32 MB ceiling) is still mapped. In
// a fresh process (ctest runs each test alone) glibc would map the 24 MB one too.
TEST(AllocatorTuning, FreedBuffersOfMegabytesStayForTheNextOne) {
#ifdef __GLIBC__
  keepFreedMemoryForReuse();
  auto touch = [](size_t bytes) {
    auto* p = static_cast<volatile char*>(std::malloc(bytes));
    for (size_t i = 0; i < bytes; i += 4096) p[i] = 1;
    return p;
  };
  const struct mallinfo2 before = mallinfo2();
  volatile char* medium = touch(24u << 20);
  EXPECT_EQ(mallinfo2().hblks, before.hblks) << "24 MB from the heap";
  std::free(const_cast<char*>(medium));
  EXPECT_GE(mallinfo2().fordblks, 24u << 20) << "and kept, free, in it";
  volatile char* large = touch(48u << 20);
  EXPECT_EQ(mallinfo2().hblks, before.hblks + 1) << "48 MB mapped";
  std::free(const_cast<char*>(large));
#else
  GTEST_SKIP() << "not glibc";
#endif
}

TEST(DepthSmoothing, TheNoiseIsMeasuredAndAveragedOutWhileTheEdgeAndTheHoleStay) {
  const double sigma = 0.008;  // the daylight greenhouse's 6-9 mm
  const cv::Mat d = twoWalls(sigma, 3);
  const std::optional<double> measured = frameDepthNoise(d, 1000, 0.5, 2.5);
  ASSERT_TRUE(measured.has_value());
  EXPECT_NEAR(*measured, sigma, 0.1 * sigma);
  // Beyond the window: none of it in range.
  EXPECT_FALSE(frameDepthNoise(d, 1000, 2.0, 3.0).has_value());
  const cv::Mat s = smoothDepth(d, 1000, 2.5 * *measured);
  const std::optional<double> after = frameDepthNoise(s, 1000, 0.5, 2.5);
  ASSERT_TRUE(after.has_value());
  EXPECT_LT(*after, 0.5 * sigma);
  int between = 0;  // no pixel smoothed into the 30 cm between the walls
  for (int v = 0; v < s.rows; ++v)
    for (int u = 250; u < 262; ++u) between += s.at<uint16_t>(v, u) > 1260 && s.at<uint16_t>(v, u) < 1440;
  EXPECT_EQ(between, 0);
  EXPECT_EQ(cv::countNonZero(s(cv::Rect(100, 200, 20, 20))), 0);  // the hole stays empty
  EXPECT_EQ(cv::countNonZero(s), cv::countNonZero(d));
  double next_to_hole = 0;  // and does not pull its neighbours: still 1.2 m on average
  for (int v = 200; v < 220; ++v) next_to_hole += s.at<uint16_t>(v, 99) + s.at<uint16_t>(v, 120);
  EXPECT_NEAR(next_to_hole / 40, 1200, 3);
  EXPECT_THROW(smoothDepth(d, 1000, 0), std::invalid_argument);
}

TEST(DepthSmoothing, AMaskedFrameIsSmoothedAsItsRecordedNoiseSays) {
  // A turntable's second pass sees only what moves: here strips 5 px wide, where no 7x7 window
  // fits, so the masked frame's own noise cannot be measured. Given the recorded frame's, it is
  // smoothed as that frame would be.
  Scan s;
  s.depth_intrinsics = kinectV2DepthIntrinsics();
  s.min_depth = 0.5, s.max_depth = 2.5;
  Frame recorded;
  recorded.depth = twoWalls(0.008, 5);
  const std::optional<double> noise = frameDepthNoise(recorded.depth, 1000, 0.5, 2.5);
  ASSERT_TRUE(noise.has_value());
  Frame masked = recorded;
  masked.depth = recorded.depth.clone();
  for (int u = 0; u < masked.depth.cols; ++u)
    if (u % 8 >= 5) masked.depth.col(u).setTo(0);
  EXPECT_FALSE(frameDepthNoise(masked.depth, 1000, 0.5, 2.5).has_value());
  ViewPreprocessingOptions o;
  o.depth_smoothing_in_sigmas = 2.5;
  o.remove_flying_pixels = false, o.remove_outliers = false, o.normal_radius = 0;
  auto nearWallSpread = [](const PointCloud& c) {  // std of z on the near wall (1.2 m)
    double sum = 0, sq = 0;
    size_t n = 0;
    for (const auto& p : c.points)
      if (p.z() < 1.35f) sum += p.z(), sq += double(p.z()) * p.z(), ++n;
    return std::sqrt(sq / double(n) - (sum / double(n)) * (sum / double(n)));
  };
  const double raw = nearWallSpread(preprocessView(masked, s, o));
  const double smoothed = nearWallSpread(preprocessView(masked, s, o, nullptr, noise));
  EXPECT_GT(raw, 0.9 * 0.008);  // not smoothed: its own noise is unknown
  EXPECT_LT(smoothed, 0.6 * raw);
}

TEST(CropBox, KeepsExactlyThePointsInsideTheBox) {
  PointCloud c;
  for (int i = 0; i < 10; ++i) c.points.emplace_back(float(i), 0.f, 0.f);
  c.points.emplace_back(NAN, 0.f, 0.f);
  const PointCloud kept = cropBox(c, Eigen::AlignedBox3f(Eigen::Vector3f(2.5f, -1, -1), Eigen::Vector3f(6.5f, 1, 1)));
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_FLOAT_EQ(kept.points.front().x(), 3.f);
  EXPECT_FLOAT_EQ(kept.points.back().x(), 6.f);
}

TEST(FlyingPixels, PixelsBetweenTwoSurfacesGoAndSmoothSurfacesStay) {
  // A box at 1.0 m in front of a wall at 2.0 m, and along its left edge a column of mixed
  // pixels at 1.5 m: the mixed column goes; the wall far from the edge and a slanted smooth
  // plane stay whole.
  cv::Mat depth(100, 100, CV_16UC1, cv::Scalar(2000));
  depth(cv::Rect(40, 20, 30, 60)).setTo(1000);
  depth(cv::Rect(39, 20, 1, 60)).setTo(1500);
  const cv::Mat out = removeFlyingPixels(depth, 1000.0);
  for (int v = 20; v < 80; ++v) EXPECT_EQ(out.at<uint16_t>(v, 39), 0) << "mixed pixel at row " << v;
  EXPECT_EQ(out.at<uint16_t>(50, 10), 2000);
  EXPECT_EQ(out.at<uint16_t>(50, 55), 1000);
  cv::Mat slope(100, 100, CV_16UC1);
  for (int v = 0; v < 100; ++v)
    for (int u = 0; u < 100; ++u) slope.at<uint16_t>(v, u) = uint16_t(1000 + 8 * u);  // 8 mm per pixel
  EXPECT_EQ(cv::countNonZero(removeFlyingPixels(slope, 1000.0)), 100 * 100);
}

TEST(StatisticalOutliers, TheOutliersGoAndThePlaneStays) {
  const PointCloud c = noisyPlane(400);
  const PointCloud kept = removeStatisticalOutliers(c, 50, 1.0);
  size_t plane = 0, outliers = 0;
  for (const auto& p : kept.points) (std::abs(p.z() - 1.0f) < 0.01f ? plane : outliers)++;
  EXPECT_EQ(outliers, 0u);
  EXPECT_GT(plane, size_t(0.95 * 40000));
}

TEST(VoxelDownsample, OnePointPerOccupiedVoxelAtTheCentroidWithAveragedColour) {
  PointCloud c;
  c.points = {{0.001f, 0.001f, 0.001f}, {0.003f, 0.003f, 0.003f}, {0.011f, 0.001f, 0.001f}, {-0.001f, 0.f, 0.f}};
  c.colors = {{0, 0, 0}, {100, 50, 10}, {7, 7, 7}, {1, 1, 1}};
  const PointCloud v = voxelDownsample(c, 0.01);
  ASSERT_EQ(v.size(), 3u);
  bool found = false;
  for (size_t i = 0; i < v.size(); ++i)
    if ((v.points[i] - Eigen::Vector3f(0.002f, 0.002f, 0.002f)).norm() < 1e-6f) {
      found = true;
      EXPECT_EQ(v.colors[i], (Rgb{50, 25, 5}));
    }
  EXPECT_TRUE(found);
  // Millimetre voxels over a 3 m scene (PCL's VoxelGrid refuses this) work.
  PointCloud wide;
  wide.points = {{-1.5f, -1.5f, 0.5f}, {1.5f, 1.5f, 3.5f}};
  EXPECT_EQ(voxelDownsample(wide, 0.001).size(), 2u);
  EXPECT_THROW(voxelDownsample(c, 0.0), std::invalid_argument);
}

TEST(Normals, PlaneNormalsAreUnitAndFaceTheCamera) {
  PointCloud c = noisyPlane(0);
  estimateNormals(c, 0.02, Eigen::Vector3f::Zero());
  ASSERT_TRUE(c.hasNormals());
  for (size_t i = 0; i < c.size(); i += 97) {
    EXPECT_NEAR(c.normals[i].norm(), 1.0f, 1e-4f);
    EXPECT_LT(c.normals[i].z(), -0.98f) << "the camera at the origin looks at z = 1 along +z";
  }
}

TEST(PlaneRemoval, TheFloorGoesAndTheObjectOnItStays) {
  PointCloud c = noisyPlane(0);
  for (int i = 0; i < 2000; ++i) c.points.emplace_back(0.01f * float(i % 20), 0.01f * float((i / 20) % 10), 0.7f + 0.001f * float(i / 200));
  const auto r = removeDominantPlane(c, 0.01);
  ASSERT_TRUE(r.plane.has_value());
  EXPECT_NEAR(std::abs((*r.plane)[2]), 1.0f, 1e-2f);
  EXPECT_EQ(r.remaining.size(), 2000u);
  EXPECT_EQ(r.removed, 40000u);
}

TEST(PlaneRemoval, WithNoFloorInViewAPlaneThroughTheObjectTakesNothing) {
  // No floor in view (a plant before a dark cloth, beyond the sensor's range): the largest plane
  // is the object's own — a broad leaf facing the camera, half the points — with a pot behind
  // it. The pot is seen through the leaf's plane (beyond the leaf, in its directions): the plane
  // is no support, and nothing is removed (before: the leaf and everything behind it, 95 % of
  // the view).
  PointCloud c;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) c.points.emplace_back(-0.15f + 0.005f * float(i), -0.15f + 0.005f * float(j), 1.0f);
  for (int k = 0; k < 3000; ++k) {
    const float a = float(M_PI) * float(k % 60) / 59, h = 0.004f * float(k / 60);  // the pot's front half, r 0.12 m
    c.points.emplace_back(0.12f * std::cos(a), -0.1f + h, 1.25f - 0.12f * std::sin(a));
  }
  const auto r = removeDominantPlane(c, 0.01);
  EXPECT_FALSE(r.plane.has_value());
  EXPECT_EQ(r.removed, 0u);
  EXPECT_EQ(r.remaining.size(), c.size());
}

TEST(PlaneRemoval, AFloorsOwnSpeckleBehindItIsNoSurfaceSeenThrough) {
  // A daylight floor with 0.7 % of its returns scattered 2-4 cm behind it, one here and one there
  // (speckle, the smoothed frame's noise tail): no surface is seen through it, and it goes, its
  // speckle with it. Counted point by point they were 0.7 % of the band, over the 0.5 % line:
  // three floors of 24 in a simulated daylight greenhouse stayed in their views so.
  PointCloud c = daylightFloor(7, 0.8f, 1.0f, 3.0f, 0.003f, 300);
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(0, 1);
  size_t speckle = 0;
  for (auto& p : c.points)
    if (u(rng) < 0.007f) p.y() += 0.02f + 0.02f * u(rng), ++speckle;
  ASSERT_GT(double(speckle), 0.005 * double(c.size()));
  const auto r = removeDominantPlane(c, 0.01);
  ASSERT_TRUE(r.plane.has_value());
  EXPECT_LT(double(r.remaining.size()), 0.01 * double(c.size()));
}

TEST(PlaneRemoval, AFloorNoisierTheFartherItIsGoesWholeAtEveryRange) {
  // A floor seen from a camera 0.8 m above it (y down), 1-4 m away, its noise growing from 3 to
  // 15 mm with range, as a daylight floor's does: the removal band follows the noise at each
  // range, so its far half does not survive as speckle (a single σ would be the near half's).
  const PointCloud c = daylightFloor(3, 0.8f, 1.0f, 4.0f, 0.004f, 300);
  const auto r = removeDominantPlane(c, 0.01);
  ASSERT_TRUE(r.plane.has_value());
  size_t far_left = 0;
  for (const auto& p : r.remaining.points) far_left += p.z() > 3.0f;
  EXPECT_LT(double(far_left), 0.01 * 100 * 100) << far_left << " far floor points survived";
}

TEST(PlaneRemoval, ADaylightFloorsPlaneIsNotTiltedByTheRansacSample) {
  // The same kind of floor (noise 3-15 mm growing with range), fitted with a 1 cm RANSAC
  // threshold: a least-squares fit to those inliers alone keeps the sample's tilt (measured on
  // simulated daylight floors: 0.1-0.65 degrees per view); refitted to the points within 3 σ of
  // their range, weighted by 1/σ², the plane is the floor's. Several noise seeds.
  for (unsigned seed : {3u, 4u, 5u, 6u}) {
    const PointCloud c = daylightFloor(seed, 0.85f, 1.5f, 3.5f, 0.006f, 200);
    const auto r = removeDominantPlane(c, 0.01);
    ASSERT_TRUE(r.plane.has_value());
    const double tilt_deg = std::acos(std::min(1.0f, std::abs((*r.plane)[1]))) * 180 / M_PI;
    EXPECT_LT(tilt_deg, 0.05) << "seed " << seed;
    EXPECT_NEAR(std::abs((*r.plane)[3]), 0.85, 0.002) << "seed " << seed;
  }
}

TEST(AimedCluster, PiecesNearThePlantJoinItButAChainOfSpeckleDoesNotLeadToTheWall) {
  PointCloud c;
  auto blob = [&](Eigen::Vector3f corner, Eigen::Vector3f size, int n) {
    std::mt19937 rng{unsigned(n)};
    std::uniform_real_distribution<float> u(0, 1);
    for (int i = 0; i < n; ++i) c.points.push_back(corner + Eigen::Vector3f(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z()));
  };
  blob({-0.1f, -0.2f, 1.0f}, {0.2f, 0.4f, 0.2f}, 12000);  // the plant, on the optical axis
  blob({0.15f, -0.2f, 1.05f}, {0.03f, 0.03f, 0.03f}, 80);  // a leaf tip torn off, 5 cm away: joins
  // Speckle clusters 12 cm apart from the plant's box to a wall 1.5 m behind it.
  for (int k = 1; k <= 11; ++k) blob({-0.02f, 0.0f, 1.2f + 0.12f * float(k)}, {0.02f, 0.02f, 0.02f}, 60);
  blob({-1.0f, -1.0f, 2.6f}, {2.0f, 2.0f, 0.02f}, 20000);  // the wall
  const PointCloud kept = keepAimedCluster(c, 0.02, 0.15);
  float deepest = 0;
  for (const auto& p : kept.points) deepest = std::max(deepest, p.z());
  EXPECT_LT(deepest, 2.1f) << "the chain led to the wall";
  EXPECT_GE(kept.size(), 12080u);
}

TEST(CentralCluster, KeepsTheClusterAtTheCentreAndDropsTheClutter) {
  PointCloud c;
  auto blob = [&](Eigen::Vector3f centre, int n) {
    for (int i = 0; i < n; ++i)
      c.points.push_back(centre + Eigen::Vector3f(0.002f * float(i % 10), 0.002f * float((i / 10) % 10), 0.002f * float(i / 100)));
  };
  blob({0, 0, 1}, 500);        // the plant, at the centre
  blob({0.5f, 0, 1}, 2000);    // a bigger box to the side
  blob({-0.4f, 0.3f, 1}, 800);
  const PointCloud kept = keepCentralCluster(c, 0.01, Eigen::Vector3f(0, 0, 1));
  ASSERT_EQ(kept.size(), 500u);
  EXPECT_LT(kept.points[0].norm(), 1.1f);
}

TEST(ViewPreprocessing, OutlierAndFlyingPixelStagesReportTheirCounts) {
  Scan s;
  s.depth_intrinsics = kinectV2DepthIntrinsics();
  s.min_depth = 0.5;
  s.max_depth = 4.5;
  Frame f;
  f.depth = test::planeDepth(s.depth_intrinsics, 1.5);
  f.depth.at<uint16_t>(100, 100) = 5000;  // beyond the range
  ViewPreprocessingReport report;
  ViewPreprocessingOptions o;
  o.voxel_size = 0.01;
  const PointCloud c = preprocessView(f, s, o, &report);
  const auto& log = report.stages;
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log[0].stage, "depth to cloud");
  // The range limit removed the far pixel; its neighbours on the plane lie between nothing: they stay.
  EXPECT_EQ(log[0].points_after, size_t(512 * 424 - 1));
  EXPECT_TRUE(c.hasNormals());
  EXPECT_EQ(log.back().points_after, c.size());
}

// The turntable axis, from the round static things on the turntable and from camera centres.
namespace {
// Camera frame, y down: the axis runs along −y through (0.05, ·, 1.5).
const Eigen::Vector3d kUp(0, -1, 0), kAxisPoint(0.05, 0.3, 1.5);
Eigen::Vector3f onAxisFrame(double r, double angle, double height) {
  return (kAxisPoint + Eigen::Vector3d(r * std::cos(angle), -height, -r * std::sin(angle))).cast<float>();
}
}  // namespace

TEST(TurntableAxis, ACircleFitRecoversCentreAndRadiusFromAHalfArc) {
  std::vector<Eigen::Vector2d> arc;
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.002);
  for (int k = 0; k <= 90; ++k) {
    const double a = M_PI * k / 90;
    arc.emplace_back(0.3 + 0.12 * std::cos(a) + noise(rng), -0.2 + 0.12 * std::sin(a) + noise(rng));
  }
  const auto c = fitCircle(arc);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->centre.x(), 0.3, 0.003);
  EXPECT_NEAR(c->centre.y(), -0.2, 0.003);
  EXPECT_NEAR(c->radius, 0.12, 0.003);
  EXPECT_FALSE(fitCircle({{0, 0}, {1, 1}, {2, 2}})) << "collinear points have no circle";
}

TEST(TurntableAxis, FoundFromThePotWallNotFromTheDiscTopOrTheClutter) {
  PointCloud still, moving;
  for (int h = 0; h < 40; ++h)  // the camera-facing half of a pot wall, radius 0.10 -> 0.13
    for (int k = 0; k < 60; ++k) still.points.push_back(onAxisFrame(0.10 + 0.03 * h / 40.0, M_PI * (1 + k / 60.0), 0.005 * h));
  for (int i = 0; i < 40; ++i)  // the disc's top, filled, radius 0.2, under the pot
    for (int k = 0; k < 40; ++k) still.points.push_back(onAxisFrame(0.1 + 0.1 * i / 40.0, 2 * M_PI * k / 40.0, -0.001));
  for (int h = 0; h < 30; ++h)  // a tin beside the turntable
    for (int k = 0; k < 40; ++k) {
      const double a = M_PI * (1 + k / 40.0);
      still.points.push_back((kAxisPoint + Eigen::Vector3d(0.45 + 0.05 * std::cos(a), -0.01 * h, 0.1 - 0.05 * std::sin(a))).cast<float>());
    }
  for (int k = 0; k < 200; ++k) moving.points.push_back(onAxisFrame(0.2 * (k % 10) / 10.0, k * 0.7, 0.3 + 0.002 * k));
  const auto axis = axisFromStaticPoints(still, moving, kUp);
  ASSERT_TRUE(axis);
  const Eigen::Vector3d d = axis->point - kAxisPoint;
  EXPECT_LT((d - d.dot(kUp) * kUp).norm(), 0.005) << "axis off by " << d.transpose();
  EXPECT_GT(axis->radius, 0.095);
  EXPECT_LT(axis->radius, 0.135);
  // A turn about it leaves the axis in place and turns the rest.
  const Eigen::Isometry3d T = axis->turn(M_PI / 2);
  EXPECT_LT((T * axis->point - axis->point).norm(), 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), M_PI / 2, 1e-9);
  EXPECT_FALSE(axisFromStaticPoints(PointCloud{}, moving, kUp)) << "nothing static: no axis";
}

TEST(TurntableAxis, FoundFromTheCircleOfCameraCentres) {
  std::vector<Eigen::Vector3d> centres;
  const Eigen::Vector3d n = Eigen::Vector3d(0.1, -1, 0.05).normalized();
  const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::UnitX()).normalized(), e2 = n.cross(e1);
  const Eigen::Vector3d centre(0.1, 0.3, 1.4);
  for (int k = 0; k < 12; ++k) centres.push_back(centre + 1.4 * (std::cos(k * M_PI / 6) * e1 + std::sin(k * M_PI / 6) * e2) + 0.8 * n);
  const auto axis = axisFromCameraCentres(centres, kUp);
  ASSERT_TRUE(axis);
  EXPECT_GT(axis->direction.dot(n), 0.9999);
  const Eigen::Vector3d d = axis->point - centre;
  EXPECT_LT((d - d.dot(n) * n).norm(), 1e-6);
  EXPECT_NEAR(axis->radius, 1.4, 1e-6);
  EXPECT_FALSE(axisFromCameraCentres({centre, centre, centre}, kUp));
}

namespace {
// What a camera 1.1 m away and 0.85 m up sees of a round pot (radius 12 cm, 25 cm high) with a
// stem and a leaf to one side on the floor, from azimuth `az`: the pot's near half sampled evenly
// across the image, 6 mm of noise along the ray. Points and floor in the camera's frame (y down).
struct PotView {
  PointCloud plant;
  Eigen::Vector4d floor;
  Eigen::Vector3d axis_foot;  // the pot's axis at floor level, in the camera's frame
};
PotView potSeenFrom(double az, unsigned seed) {
  const Eigen::Vector3d cam_w(1.1 * std::cos(az), 1.1 * std::sin(az), 0.85), target_w(0, 0, 0.15);
  const Eigen::Vector3d zc = (target_w - cam_w).normalized(), xc = zc.cross(Eigen::Vector3d::UnitZ()).normalized(), yc = zc.cross(xc);
  Eigen::Isometry3d T_cam_world = Eigen::Isometry3d::Identity();
  T_cam_world.linear() << xc.transpose(), yc.transpose(), zc.transpose();
  T_cam_world.translation() = -T_cam_world.linear() * cam_w;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.006);
  PotView v;
  auto add = [&](const Eigen::Vector3d& pw) {
    const Eigen::Vector3d pc = T_cam_world * pw;
    v.plant.points.push_back((pc + noise(rng) * pc.normalized()).cast<float>());
  };
  const Eigen::Vector2d to_cam = Eigen::Vector2d(cam_w.x(), cam_w.y()).normalized(), side(-to_cam.y(), to_cam.x());
  for (int i = -40; i <= 40; ++i) {  // evenly across: x = r·s, the wall at depth r·sqrt(1 − s²) in front of the axis
    const double s = i / 41.0, r = 0.12;
    const Eigen::Vector2d p = r * s * side + r * std::sqrt(1 - s * s) * to_cam;
    for (int k = 0; k <= 25; ++k) add({p.x(), p.y(), 0.01 * k});
  }
  for (int k = 0; k < 40; ++k) add({0.0, 0.0, 0.25 + 0.01 * k});                     // the stem
  for (int k = 0; k < 300; ++k) add({0.05 + 0.001 * k, 0.02, 0.45 + 0.0002 * k});  // a leaf
  const Eigen::Vector3d up_c = T_cam_world.linear() * Eigen::Vector3d::UnitZ();
  v.floor << up_c, -up_c.dot(T_cam_world * Eigen::Vector3d::Zero());
  v.axis_foot = T_cam_world * Eigen::Vector3d::Zero();
  return v;
}
}  // namespace

TEST(CropBox, AMeshKeepsTheTrianglesWhollyInsideWithTheirVerticesAndColours) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {2, 0, 0}, {0.1f, 0.1f, 0}};
  m.colors = {{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}, {5, 5, 5}};
  m.triangles = {{0, 3, 2}, {4, 2, 1}};  // the first reaches out of the box
  const Eigen::AlignedBox3f box(Eigen::Vector3f(-0.5f, -0.5f, -0.5f), Eigen::Vector3f(0.5f, 0.5f, 0.5f));
  const TriangleMesh c = cropBox(m, box);
  ASSERT_EQ(c.triangles.size(), 1u);
  ASSERT_EQ(c.vertices.size(), 3u);
  ASSERT_EQ(c.colors.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(c.vertices[size_t(c.triangles[0][k])], m.vertices[size_t(m.triangles[1][k])]);
  EXPECT_EQ(c.colors[size_t(c.triangles[0][0])].r, 5);
  // In another frame: the box 1.9-2.1 m along x of a frame shifted by -2 m holds vertex 3 only.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = -2;
  EXPECT_TRUE(cropBox(m, box, T).triangles.empty());
}

TEST(PlantAxis, APotsAxisIsFoundFromItsNearHalfFromEverySide) {
  // The median of the visible wall lies (√3/2)·r in front of the axis; the push puts it back.
  for (int k = 0; k < 8; ++k) {
    const PotView v = potSeenFrom(k * M_PI / 4, unsigned(k) + 1);
    const auto foot = plantAxisPoint(v.plant, v.floor);
    ASSERT_TRUE(foot) << "side " << k;
    EXPECT_LT((*foot - v.axis_foot).norm(), 0.015) << "side " << k << ": " << foot->transpose() << " vs " << v.axis_foot.transpose();
    EXPECT_NEAR(v.floor.head<3>().dot(*foot) + v.floor[3], 0.0, 1e-9) << "on the floor";
  }
  // A box the isolation merged with the plant, 30 cm beside the pot, is not taken for its base:
  // its face towards the camera, 12 cm square, to the pot's right (the camera's x is horizontal).
  PotView v = potSeenFrom(0.3, 9);
  const Eigen::Vector3d up = v.floor.head<3>();
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 12; ++k)
      v.plant.points.push_back((v.axis_foot + Eigen::Vector3d(0.30 + 0.01 * i, 0, 0) + 0.01 * k * up).cast<float>());
  const auto foot = plantAxisPoint(v.plant, v.floor);
  ASSERT_TRUE(foot);
  EXPECT_LT((*foot - v.axis_foot).norm(), 0.015) << foot->transpose() << " vs " << v.axis_foot.transpose();
}

TEST(PlantAxis, LeavesArchingTowardsTheCameraDoNotHideThePotsAxis) {
  // A sugarcane in clutter, measured: its leaves towards the camera pulled the whole plant's
  // median 35 cm in front of the pot, and no base point lay within 20 cm of it. Here a sheet of
  // leaf 30-45 cm in front of the pot, 35-60 cm up, outnumbers the pot two to one.
  PotView v = potSeenFrom(0.3, 11);
  const Eigen::Vector3d up = v.floor.head<3>();
  const Eigen::Vector3d to_cam = -(v.axis_foot - up.dot(v.axis_foot) * up).normalized();  // horizontal, towards the camera
  const Eigen::Vector3d side = up.cross(to_cam);
  for (int i = 0; i < 80; ++i)
    for (int k = 0; k < 50; ++k)
      v.plant.points.push_back(
          (v.axis_foot + (0.30 + 0.15 * i / 80.0) * to_cam + 0.002 * (k - 25) * side + (0.35 + 0.005 * k) * up).cast<float>());
  const auto foot = plantAxisPoint(v.plant, v.floor);
  ASSERT_TRUE(foot);
  EXPECT_LT((*foot - v.axis_foot).norm(), 0.015) << foot->transpose() << " vs " << v.axis_foot.transpose();
}

TEST(PlantAxis, NoAxisFromTooFewPoints) {
  PointCloud few;
  for (int k = 0; k < 10; ++k) few.points.emplace_back(0.0f, 0.5f, 1.0f + 0.01f * float(k));
  EXPECT_FALSE(plantAxisPoint(few, Eigen::Vector4d(0, -1, 0, 0.6)));
}

TEST(ExcessGreen, TellsLeavesFromPotSoilGreyAndClothingAndCountsOnlyColouredPoints) {
  EXPECT_NEAR(excessGreen({40, 120, 30}), (240.0 - 70) / 190, 1e-12);  // a leaf in shade
  EXPECT_NEAR(excessGreen({128, 128, 128}), 0, 1e-12);
  EXPECT_LT(excessGreen({115, 46, 20}), 0);  // terracotta
  EXPECT_LT(excessGreen({15, 10, 6}), 0);    // soil
  EXPECT_LT(excessGreen({51, 64, 102}), 0);  // blue clothing
  EXPECT_EQ(excessGreen({0, 0, 0}), 0);
  PointCloud c;
  for (int i = 0; i < 10; ++i) c.points.emplace_back(float(i), 0.f, 1.f);
  EXPECT_FALSE(greenShare(c)) << "no colours";
  c.colors.assign(10, Rgb{0, 0, 0});
  EXPECT_FALSE(greenShare(c)) << "none coloured";
  c.colors[0] = c.colors[1] = c.colors[2] = {40, 120, 30};
  c.colors[3] = {115, 46, 20};
  ASSERT_TRUE(greenShare(c));
  EXPECT_NEAR(*greenShare(c), 0.75, 1e-12) << "3 of the 4 coloured points; the black ones are not counted";
}
