// capture/camera: projection and unprojection with lens distortion.
#include <gtest/gtest.h>

#include "capture/camera.hpp"
#include "capture/pixel_rays.hpp"

using namespace plantrec;

TEST(CameraIntrinsics, ProjectOfUnprojectReturnsThePixelToSubPixelAcrossTheKinectImage) {
  const CameraIntrinsics K = kinectV2DepthIntrinsics();
  double worst = 0;
  for (int v = 0; v < K.height; v += 7)
    for (int u = 0; u < K.width; u += 7) {
      const Eigen::Vector2d uv(u, v);
      const auto back = K.project(K.unproject(uv, 1.7));
      ASSERT_TRUE(back.has_value());
      worst = std::max(worst, (*back - uv).norm());
    }
  EXPECT_LT(worst, 1e-3) << "worst round-trip error in pixels";
}

TEST(CameraIntrinsics, UnprojectOfProjectReturnsThePoint) {
  const CameraIntrinsics K = kinectV2DepthIntrinsics();
  const Eigen::Vector3d p(0.31, -0.22, 1.4);
  const auto uv = K.project(p);
  ASSERT_TRUE(uv);
  EXPECT_LT((K.unproject(*uv, p.z()) - p).norm(), 1e-6);
}

TEST(CameraIntrinsics, DistortionMovesCornerPixelsAsTheKinectLensDoes) {
  CameraIntrinsics K = kinectV2DepthIntrinsics();
  CameraIntrinsics pinhole = K;
  pinhole.distortion = {};
  const Eigen::Vector3d corner_ray(0.6, 0.5, 1.0);
  const double shift = (*K.project(corner_ray) - *pinhole.project(corner_ray)).norm();
  EXPECT_GT(shift, 2.0) << "Kinect v2 distortion is several pixels near the corners";
  const Eigen::Vector3d centre(0, 0, 1);
  EXPECT_LT((*K.project(centre) - *pinhole.project(centre)).norm(), 1e-9);
}

TEST(CameraIntrinsics, PointsBehindTheCameraDoNotProject) {
  EXPECT_FALSE(kinectV2DepthIntrinsics().project(Eigen::Vector3d(0, 0, -1)));
}

TEST(CameraIntrinsics, PresetsMatchTheKinectV2) {
  const auto d = kinectV2DepthIntrinsics(), c = kinectV2ColorIntrinsics();
  EXPECT_EQ(d.width, 512);
  EXPECT_EQ(d.height, 424);
  EXPECT_EQ(c.width, 1920);
  EXPECT_EQ(c.height, 1080);
  // Horizontal field of view about 70.6 degrees for depth, 84.1 for colour.
  EXPECT_NEAR(2 * std::atan(d.width / 2.0 / d.fx) * 180 / M_PI, 70.6, 1.0);
  EXPECT_NEAR(2 * std::atan(c.width / 2.0 / c.fx) * 180 / M_PI, 84.1, 1.0);
  EXPECT_NEAR(kinectV2T_color_depth().translation().norm(), 0.052, 0.001);
}

TEST(CameraIntrinsics, ImpossibleValuesAreRejectedWithTheirName) {
  CameraIntrinsics K = kinectV2DepthIntrinsics();
  K.fx = -1;
  try {
    K.validate("depth intrinsics");
    FAIL() << "negative focal length accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth intrinsics"), std::string::npos);
  }
  K = kinectV2DepthIntrinsics();
  K.cy = NAN;
  EXPECT_THROW(K.validate("x"), std::invalid_argument);
  K = kinectV2DepthIntrinsics();
  K.width = 0;
  EXPECT_THROW(K.validate("x"), std::invalid_argument);
}

TEST(PixelRays, EachRayUnprojectsItsPixel) {
  const CameraIntrinsics K = kinectV2DepthIntrinsics();
  const auto rays = pixelRays(K);
  ASSERT_EQ(rays.size(), size_t(K.width * K.height));
  for (int idx : {0, 1234, 100000, 217087}) {
    const auto uv = K.project(rays[size_t(idx)].cast<double>());
    EXPECT_NEAR(uv->x(), idx % K.width, 1e-3);
    EXPECT_NEAR(uv->y(), idx / K.width, 1e-3);
  }
}
