// sim/tof_sensor: the simulated Kinect v2 behaves as the noise model and a real ToF pixel do.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "sim/ray_scene.hpp"
#include "sim/surroundings.hpp"
#include "sim/tof_sensor.hpp"
#include "sim/view_planner.hpp"

using namespace plantrec;

namespace {

// A 6 m x 6 m wall through `centre`, turned by `yaw` about the vertical axis, with the camera
// at the origin looking along +x (world z up).
SurfaceModel wall(double distance, double yaw_deg) {
  TriangleMesh m;
  const double yaw = yaw_deg * M_PI / 180;
  const Eigen::Vector3d c(distance, 0, 0), a(-std::sin(yaw), std::cos(yaw), 0), up(0, 0, 1);
  const Eigen::Vector3d corners[4] = {c - 3 * a - 3 * up, c + 3 * a - 3 * up, c + 3 * a + 3 * up, c - 3 * a + 3 * up};
  for (const auto& p : corners)
    m.vertices.push_back(p.cast<float>());
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  SurfaceModel s;
  s.addPart("wall", m, {{0.8f, 0.8f, 0.8f}, 0.8f});
  return s;
}

Eigen::Isometry3d cameraLookingAlongX() { return lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)); }

struct Residuals {
  double mean = 0, std = 0;
  size_t n = 0, valid = 0, total = 0;
};

// Simulated minus true depth (mm) over the image centre (a square of `half` pixels).
Residuals residuals(const DepthRender& r, int half = 60) {
  Residuals out;
  double s = 0, s2 = 0;
  const int cu = r.depth.cols / 2, cv_ = r.depth.rows / 2;
  for (int v = cv_ - half; v < cv_ + half; ++v)
    for (int u = cu - half; u < cu + half; ++u) {
      ++out.total;
      const uint16_t d = r.depth.at<uint16_t>(v, u);
      if (!d) continue;
      ++out.valid;
      const double e = d - 1000.0 * r.truth.at<float>(v, u);
      s += e, s2 += e * e, ++out.n;
    }
  out.mean = s / double(out.n);
  out.std = std::sqrt(std::max(0.0, s2 / double(out.n) - out.mean * out.mean));
  return out;
}

}  // namespace

TEST(TofSensor, AxialNoiseOnAFrontalWallMatchesTheFankhauserModelAt1To3Metres) {
  const TofSensor sensor{TofSensorModel{}};
  for (double z : {1.0, 2.0, 3.0}) {
    RayScene scene;
    scene.add(wall(z, 0), SceneMount::Fixed);
    scene.commit();
    const DepthRender r = sensor.render(scene, cameraLookingAlongX(), 7, 0, RenderTruth::With);
    const Residuals e = residuals(r);
    // 1 mm quantisation adds a variance of 1/12 mm².
    const double model = std::sqrt(std::pow(1000 * sensor.model().axialSigma(z, 0.0), 2) + 1.0 / 12);
    EXPECT_NEAR(e.std, model, 0.15 * model) << "at " << z << " m";
    EXPECT_LT(std::abs(e.mean), 0.1 * model + 0.05) << "biased at " << z << " m";
    EXPECT_GT(double(e.valid), 0.99 * double(e.total));
  }
}

TEST(TofSensor, NoiseGrowsWithIncidenceAsTheModelSaysAndGrazingPixelsDrop) {
  const TofSensor sensor{TofSensorModel{}};
  double previous = 0;
  for (double yaw : {0.0, 45.0, 70.0}) {
    RayScene scene;
    scene.add(wall(2.0, yaw), SceneMount::Fixed);
    scene.commit();
    const DepthRender r = sensor.render(scene, cameraLookingAlongX(), 11, 0, RenderTruth::With);
    const Residuals e = residuals(r, 20);  // near the centre the incidence is the wall's yaw
    const double model = std::sqrt(std::pow(1000 * sensor.model().axialSigma(2.0, yaw * M_PI / 180), 2) + 1.0 / 12);
    EXPECT_NEAR(e.std, model, 0.15 * model) << "at " << yaw << " degrees";
    EXPECT_GT(e.std, previous);
    previous = e.std;
  }
  RayScene grazing;
  grazing.add(wall(2.0, 85.0), SceneMount::Fixed);
  grazing.commit();
  const DepthRender r = sensor.render(grazing, cameraLookingAlongX(), 11, 0, RenderTruth::With);
  EXPECT_LT(residuals(r, 20).valid, 0.02 * 1600) << "beyond the grazing limit the pixels drop";
}

TEST(TofSensor, FlyingPixelsLieBetweenABoxAndTheWallBehindItAndNowhereElse) {
  RayScene scene;
  scene.add(wall(2.0, 0), SceneMount::Fixed);
  SurfaceModel box;
  box.addPart("box", makeBox({0.9, -0.2, -0.2}, {1.1, 0.2, 0.2}), {{0.5f, 0.5f, 0.5f}, 0.6f});
  scene.add(box, SceneMount::Fixed);
  scene.commit();
  const TofSensor sensor{TofSensorModel{}};
  const DepthRender r = sensor.render(scene, cameraLookingAlongX(), 3, 0, RenderTruth::With);
  int between = 0, between_far_from_edge = 0;
  for (int v = 1; v + 1 < r.depth.rows; ++v)
    for (int u = 1; u + 1 < r.depth.cols; ++u) {
      const double d = r.depth.at<uint16_t>(v, u) / 1000.0;
      if (!(d > 0.95 && d < 1.9)) continue;
      ++between;
      // Near the silhouette: within 4 pixels of a change of the true depth by 0.5 m or more.
      bool near_edge = false;
      for (int dv = -4; dv <= 4 && !near_edge; ++dv)
        for (int du = -4; du <= 4; ++du) {
          const int x = std::clamp(u + du, 0, r.depth.cols - 1), y = std::clamp(v + dv, 0, r.depth.rows - 1);
          if (std::abs(r.truth.at<float>(y, x) - r.truth.at<float>(v, u)) > 0.5f) near_edge = true;
        }
      between_far_from_edge += !near_edge;
    }
  // The box at 0.9 m spans about 150 x 150 pixels: its outline is about 600 pixels long.
  EXPECT_GT(between, 150) << "a ToF pixel that sees two surfaces returns a depth between them";
  EXPECT_EQ(between_far_from_edge, 0) << "smooth surfaces have no flying pixels";
  // With one ray per pixel there are none.
  TofSensorModel single;
  single.mixed_pixels = false;
  const DepthRender r1 = TofSensor(single).render(scene, cameraLookingAlongX(), 3, 0, RenderTruth::With);
  int between1 = 0;
  for (int v = 0; v < r1.depth.rows; ++v)
    for (int u = 0; u < r1.depth.cols; ++u) {
      const double d = r1.depth.at<uint16_t>(v, u) / 1000.0;
      between1 += d > 0.95 && d < 1.9;
    }
  EXPECT_LT(between1, between / 10);
}

TEST(TofSensor, DarkFarSurfacesDropOutAndBrightNearOnesDoNot) {
  TofSensorModel m;
  RayScene dark;
  SurfaceModel w = wall(4.2, 0);
  w.materials[0].ir_reflectivity = 0.02f;  // amplitude 1500 * 0.02 / 4.2² = 1.7 < 3
  dark.add(w, SceneMount::Fixed);
  dark.commit();
  const TofSensor sensor{m};
  EXPECT_LT(residuals(sensor.render(dark, cameraLookingAlongX(), 1, 0, RenderTruth::With)).valid, 10u);
  RayScene bright;
  bright.add(wall(1.0, 0), SceneMount::Fixed);
  bright.commit();
  EXPECT_GT(residuals(sensor.render(bright, cameraLookingAlongX(), 1, 0, RenderTruth::With)).valid, 14000u);
}

TEST(TofSensor, MultipathAddsAPositiveBiasInACorner) {
  TofSensorModel m;
  m.multipath_bias = 0.01;
  RayScene scene;
  scene.add(wall(1.5, 0), SceneMount::Fixed);
  SurfaceModel side;  // a second wall meeting the first at a right angle, just beside the view centre
  side.addPart("side", makeBox({0.8, 0.02, -1}, {1.5, 0.03, 1}), {{0.8f, 0.8f, 0.8f}, 0.9f});
  scene.add(side, SceneMount::Fixed);
  scene.commit();
  const DepthRender r = TofSensor(m).render(scene, cameraLookingAlongX(), 5, 0, RenderTruth::With);
  // Main-wall pixels 3-9 cm beside the side wall (image left of it, u < 239) see it closely;
  // main-wall pixels far from it (u > 400) see nothing within 25 cm.
  auto meanBias = [&](int u0, int u1) {
    double bias = 0;
    int n = 0;
    for (int v = 190; v < 220; ++v)
      for (int u = u0; u < u1; ++u) {
        const uint16_t d = r.depth.at<uint16_t>(v, u);
        if (d && r.truth.at<float>(v, u) > 1.49f) bias += d - 1000.0 * r.truth.at<float>(v, u), ++n;
      }
    EXPECT_GT(n, 200);
    return bias / n;
  };
  EXPECT_GT(meanBias(225, 238), 0.5) << "mm, in the corner";
  EXPECT_LT(std::abs(meanBias(400, 420)), 0.3) << "mm, on the open wall";
}

TEST(TofSensor, SameSeedGivesIdenticalFramesWithOneAndTwoThreads) {
  RayScene scene;
  scene.add(wall(2.0, 30), SceneMount::Fixed);
  SurfaceModel box;
  box.addPart("box", makeBox({1.0, -0.2, -0.2}, {1.2, 0.2, 0.2}), {});
  scene.add(box, SceneMount::Fixed);
  scene.commit();
  const TofSensor sensor{TofSensorModel{}};
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const DepthRender a = sensor.render(scene, cameraLookingAlongX(), 42, 3);
  omp_set_num_threads(2);
  const DepthRender b = sensor.render(scene, cameraLookingAlongX(), 42, 3);
  const DepthRender c = sensor.render(scene, cameraLookingAlongX(), 43, 3);
  omp_set_num_threads(saved);
  EXPECT_EQ(cv::countNonZero(a.depth != b.depth), 0);
  EXPECT_GT(cv::countNonZero(a.depth != c.depth), 1000) << "another seed, other noise";
}

TEST(TofSensorModel, ImpossibleValuesAreRefused) {
  TofSensorModel m;
  m.min_depth = 5;
  EXPECT_THROW(m.validate("x"), std::invalid_argument);
  m = TofSensorModel{};
  m.depth.fx = 0;
  EXPECT_THROW(TofSensor{m}, std::invalid_argument);
  m = TofSensorModel{};
  m.max_incidence_deg = 120;
  EXPECT_THROW(m.validate("x"), std::invalid_argument);
}
