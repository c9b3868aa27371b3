// sim/: the daylight sensor model (ambient shot noise, speckle) and the depth statistics that
// compare it with real recordings (capture/depth_statistics, sim/sensor_fit).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "capture/depth_statistics.hpp"
#include "capture/random.hpp"
#include "sim/plant_generator.hpp"
#include "sim/ray_scene.hpp"
#include "sim/sensor_fit.hpp"
#include "sim/tof_sensor.hpp"
#include "sim/view_planner.hpp"
#include "capture/view_preprocessing.hpp"

using namespace plantrec;

namespace {

// A vertical wall facing the camera at `distance` along +x; its left half (y > 0, the image's
// left) has reflectivity `left`, its right half `right`.
SurfaceModel twoToneWall(double distance, float left, float right) {
  SurfaceModel s;
  for (int side = 0; side < 2; ++side) {
    TriangleMesh m;
    const double y0 = side == 0 ? 0.0 : -4.0, y1 = side == 0 ? 4.0 : 0.0;
    for (const auto& p : {Eigen::Vector3d(distance, y0, -3), Eigen::Vector3d(distance, y1, -3),
                          Eigen::Vector3d(distance, y1, 3), Eigen::Vector3d(distance, y0, 3)})
      m.vertices.push_back(p.cast<float>());
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.addPart(side == 0 ? "left" : "right", m, {{0.5f, 0.5f, 0.5f}, side == 0 ? left : right});
  }
  return s;
}

struct Patch {
  double std_mm = 0, valid_share = 0;
};

// Noise (against the truth) and valid share of a 60x60 patch centred at column u.
Patch patch(const DepthRender& r, int u_centre) {
  double s = 0, s2 = 0;
  size_t n = 0, total = 0;
  const int vc = r.depth.rows / 2;
  for (int v = vc - 30; v < vc + 30; ++v)
    for (int u = u_centre - 30; u < u_centre + 30; ++u) {
      ++total;
      const uint16_t d = r.depth.at<uint16_t>(v, u);
      if (!d) continue;
      const double e = d - 1000.0 * r.truth.at<float>(v, u);
      s += e, s2 += e * e, ++n;
    }
  Patch p;
  p.valid_share = double(n) / double(total);
  if (n > 1) p.std_mm = std::sqrt(std::max(0.0, s2 / double(n) - (s / double(n)) * (s / double(n))));
  return p;
}

DepthRender renderWall(const TofSensorModel& m, double distance, float left, float right) {
  RayScene scene;
  scene.add(twoToneWall(distance, left, right), SceneMount::Fixed);
  scene.commit();
  return TofSensor(m).render(scene, lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)), 3, 0, RenderTruth::With);
}

TofSensorModel daylightSensor() {
  TofSensorModel m;
  m.setAmbientPreset("daylight");
  return m;
}

}  // namespace

TEST(DaylightSensor, NoiseFollowsTheAmplitudeRatioOnAWallOfTwoReflectivities) {
  // Shot noise of the ambient light alone (no Fankhauser term, no dropout, no bias):
  // σ = k √B / A with B ∝ ρ and A ∝ ρ, so σ_dark / σ_bright = (A_b / A_d) · √(B_d / B_b) = √(ρ_b / ρ_d).
  TofSensorModel m = daylightSensor();
  m.axial_noise = {0, 0, 0, 0};
  m.min_snr = 0, m.intensity_bias = 0, m.quantisation = 0.0001;
  const DepthRender r = renderWall(m, 1.5, 0.2f, 0.8f);
  const Patch dark = patch(r, 100), bright = patch(r, 412);
  ASSERT_GT(dark.valid_share, 0.99);
  ASSERT_GT(bright.std_mm, 0.5);
  EXPECT_NEAR(dark.std_mm / bright.std_mm, 2.0, 0.15) << dark.std_mm << " vs " << bright.std_mm << " mm";
  // Indoors (no ambient) the same wall keeps the Fankhauser noise, the same on both halves.
  const DepthRender in = renderWall(TofSensorModel{}, 1.5, 0.2f, 0.8f);
  EXPECT_NEAR(patch(in, 100).std_mm / patch(in, 412).std_mm, 1.0, 0.12);
}

TEST(DaylightSensor, SpeckleRisesWithDistanceAndDarkness) {
  const TofSensorModel m = daylightSensor();
  const DepthRender near = renderWall(m, 1.5, 0.1f, 0.6f), far = renderWall(m, 3.0, 0.1f, 0.6f);
  const Patch near_dark = patch(near, 100), near_bright = patch(near, 412);
  const Patch far_dark = patch(far, 100), far_bright = patch(far, 412);
  EXPECT_LT(near_dark.valid_share, near_bright.valid_share);
  EXPECT_LT(far_bright.valid_share, near_bright.valid_share);
  EXPECT_LT(far_dark.valid_share, far_bright.valid_share);
  EXPECT_LT(far_dark.valid_share, 0.9) << "a dark wall at 3 m in daylight must speckle";
  EXPECT_GT(near_bright.valid_share, 0.95) << "a bright wall at 1.5 m stays whole";
  // The same walls indoors lose nothing.
  EXPECT_GT(patch(renderWall(TofSensorModel{}, 3.0, 0.1f, 0.6f), 100).valid_share, 0.99);
}

TEST(DaylightSensor, CrosstalkTrailsFlyingPixelsBehindANearEdgeAndLeavesAWallAlone) {
  // A bright plate 1 m away covering the left of the view, a wall 2.5 m behind it: with
  // crosstalk the dim wall pixels beside the plate's edge are pulled towards it (between).
  SurfaceModel s = twoToneWall(2.5, 0.5f, 0.5f);
  TriangleMesh plate;
  for (const auto& p : {Eigen::Vector3d(1, 0.0, -1), Eigen::Vector3d(1, 2, -1), Eigen::Vector3d(1, 2, 1), Eigen::Vector3d(1, 0.0, 1)})
    plate.vertices.push_back(p.cast<float>());
  plate.triangles = {{0, 1, 2}, {0, 2, 3}};
  s.addPart("plate", plate, {{0.5f, 0.5f, 0.5f}, 0.6f});
  RayScene scene;
  scene.add(s, SceneMount::Fixed);
  scene.commit();
  const auto T = lookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0));
  TofSensorModel m;  // indoor: no speckle, so only the edge model differs
  const DepthStatistics plain = computeDepthStatistics(TofSensor(m).render(scene, T, 3, 0).depth);
  m.crosstalk = 0.05;
  const DepthStatistics cross = computeDepthStatistics(TofSensor(m).render(scene, T, 3, 0).depth);
  ASSERT_GT(plain.discontinuity_share, 0.0);
  EXPECT_GT(cross.flying_share, plain.flying_share + 0.08) << plain.flying_share << " -> " << cross.flying_share;
  // On the flat wall alone the point-spread function conserves the light: same depths, same noise.
  TofSensorModel flat;
  const DepthRender a = renderWall(flat, 1.5, 0.5f, 0.5f);
  flat.crosstalk = 0.05;
  const DepthRender b = renderWall(flat, 1.5, 0.5f, 0.5f);
  EXPECT_NEAR(patch(a, 256).std_mm, patch(b, 256).std_mm, 0.05);
  EXPECT_NEAR(cv::mean(a.depth)[0], cv::mean(b.depth)[0], 0.5);
}

TEST(DaylightSensor, FramesAreTheSameForAnyThreadCount) {
  const TofSensorModel m = daylightSensor();
  RayScene scene;
  const auto plant = generatePlant(plantSpecies("pepper"), 3);
  scene.add(plant.model, SceneMount::Fixed);
  scene.commit();
  const TofSensor sensor(m);
  const auto T = lookAt({1.1, 0, 0.3}, {0, 0, 0.1});
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  const cv::Mat a = sensor.render(scene, T, 5, 2).depth;
  omp_set_num_threads(2);
  const cv::Mat b = sensor.render(scene, T, 5, 2).depth;
  omp_set_num_threads(before);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::countNonZero(a), 1000);
}

TEST(DepthStatistics, ConstructedFramesGiveTheKnownAnswers) {
  // A tilted plane at 1.2 m with Gaussian noise of σ = 5 mm (no rounding: 0.1 mm units).
  cv::Mat d(70, 70, CV_16UC1);
  SeededRng rng(4);
  for (int v = 0; v < 70; ++v)
    for (int u = 0; u < 70; ++u) d.at<uint16_t>(v, u) = uint16_t(std::lround(10 * (1200 + 0.8 * u - 0.3 * v + 5 * rng.normal())));
  DepthStatistics s = computeDepthStatistics(d, 10000);
  EXPECT_DOUBLE_EQ(s.valid_share, 1.0);
  ASSERT_TRUE(s.local_noise_mm[0].has_value());
  EXPECT_EQ(s.noise_windows[0], 100u);
  EXPECT_NEAR(*s.local_noise_mm[0], 5.0, 0.3);
  EXPECT_FALSE(s.local_noise_mm[1].has_value());
  EXPECT_EQ(s.isolated_share, 0.0);

  // Known pixels: a lone pixel (isolated), a step edge with a pixel between its sides.
  cv::Mat e = cv::Mat::zeros(5, 9, CV_16UC1);
  e.at<uint16_t>(0, 0) = 1000;                          // isolated
  for (int u = 3; u < 9; ++u) e.at<uint16_t>(2, u) = u < 6 ? 1000 : 1500;
  e.at<uint16_t>(2, 6) = 1250;                          // between 1000 (left) and 1500 (right)
  s = computeDepthStatistics(e, 1000);
  EXPECT_DOUBLE_EQ(s.valid_share, 7.0 / 45.0);
  EXPECT_DOUBLE_EQ(s.isolated_share, 1.0 / 7.0);
  // Discontinuities (neighbour range > 100 mm): (2,5) sees 1000 and 1250, (2,6) 1000 and 1500,
  // (2,7) 1250 and 1500; only (2,6) lies more than 30 mm inside its range: between.
  EXPECT_DOUBLE_EQ(s.discontinuity_share, 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.flying_share, 1.0 / 3.0);
  EXPECT_THROW(computeDepthStatistics(cv::Mat::zeros(4, 4, CV_8UC1)), std::invalid_argument);
}

TEST(DepthStatistics, TheDaylightGreenhouseIsFarWorseThanIndoorsAndNearTheRealRecording) {
  const RecordingSetup setup;
  const SurfaceModel plant = recordingSetupPlant(setup);
  const DepthStatistics indoor = simulatedStatistics(plant, recordingSetupOptions(setup, plant, TofSensorModel{}));
  const DepthStatistics day = simulatedStatistics(plant, recordingSetupOptions(setup, plant, daylightSensor()));
  ASSERT_TRUE(indoor.local_noise_mm[0] && day.local_noise_mm[0]);
  EXPECT_GT(*day.local_noise_mm[0], 2.5 * *indoor.local_noise_mm[0]);
  EXPECT_GT(day.isolated_share, 10 * indoor.isolated_share);
  EXPECT_LT(day.valid_share, 0.8 * indoor.valid_share);
  // Against the real recording's figures (../shared/data/kinect-v2-greenhouse/stats.json, quoted
  // in the realism issue): every statistic within 30 % (the benchmark prints each; 27 % today).
  DepthStatistics real;
  real.valid_share = 0.265, real.discontinuity_share = 0.0593, real.flying_share = 0.497, real.isolated_share = 0.0319;
  real.local_noise_mm = {6.29, 10.44, 10.34, 9.90};
  EXPECT_LT(worstRelativeError(day, real), 0.30);
}

TEST(DaylightSensor, ThePresetFileHoldsTheBuiltInDaylightValues) {
  const TofSensorModel file = readSensorPreset(std::string(PLANTREC_SOURCE_DIR) + "/assets/sensors/kinect_v2_daylight.json");
  const TofSensorModel built_in = daylightSensor();
  EXPECT_DOUBLE_EQ(file.ambient, built_in.ambient);
  EXPECT_DOUBLE_EQ(file.ambient_noise, built_in.ambient_noise);
  EXPECT_DOUBLE_EQ(file.min_snr, built_in.min_snr);
  EXPECT_DOUBLE_EQ(file.snr_spread, built_in.snr_spread);
  EXPECT_DOUBLE_EQ(file.intensity_bias, built_in.intensity_bias);
  EXPECT_DOUBLE_EQ(file.crosstalk, built_in.crosstalk);
  TofSensorModel m;
  EXPECT_THROW(m.setAmbientPreset("moonlight"), std::invalid_argument);
}

TEST(Greenhouse, ThePreprocessedViewHoldsThePlantAndPotNotThePersonOrThePoles) {
  // A daylight greenhouse as the real recording has it; each view preprocessed as a
  // reconstruction does (floor band, the aimed-at object): the kept pixels, looked up in the
  // ground-truth object ids, must be the plant's.
  const RecordingSetup setup;
  const SurfaceModel plant = recordingSetupPlant(setup);
  const ScanSimulationOptions o = recordingSetupOptions(setup, plant, daylightSensor());
  SimulationScene s = buildSimulationScene(plant, o);
  const TofSensor sensor(o.sensor);
  const Scan meta = simulatedScanMetadata(o.sensor, true);
  ViewPreprocessingOptions p;
  p.max_depth = 2.5;
  p.remove_plane = true;
  p.voxel_size = 0.002;
  p.isolate_plant = true;
  const auto views = planViews(o);
  size_t person_seen = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    const DepthRender r = sensor.render(*s.scene, views[i].T_world_cam, o.seed, i, RenderTruth::With);
    Frame f;
    f.depth = r.depth;
    const PointCloud cloud = preprocessView(f, meta, p);
    const cv::Mat kept = keptDepth(f, cloud, meta.depth_intrinsics);
    size_t plant_px = 0, other = 0, plant_valid = 0;
    for (int v = 0; v < r.depth.rows; ++v)
      for (int u = 0; u < r.depth.cols; ++u) {
        const int id = r.object_id.at<int>(v, u);
        const bool is_plant = id >= s.plant_first && id < s.plant_end;
        person_seen += !is_plant && id >= 0 && s.scene->objectName(id) == "person" && r.depth.at<uint16_t>(v, u) && r.truth.at<float>(v, u) < 2.5f;
        plant_valid += is_plant && r.depth.at<uint16_t>(v, u) != 0;
        if (!kept.at<uint16_t>(v, u)) continue;
        (is_plant ? plant_px : other)++;
      }
    // The kept mask is dilated by a pixel: the floor right below the pot and a rim of background
    // around leaves count as "other"; a pole or the person would be thousands of pixels.
    EXPECT_GT(double(plant_px), 0.6 * double(plant_valid)) << "view " << i << ": the plant lost";
    EXPECT_LT(double(other), 0.35 * double(plant_px)) << "view " << i << ": " << other << " pixels of something else kept";
  }
  EXPECT_GT(person_seen, 500u) << "the scene must put the person in range of some view";
}
