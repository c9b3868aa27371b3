// Simulator throughput: depth frames with the full noise model, beside the raw Embree
// primary-ray rate on the same scene (the physical limit), and colour frames.
#include <cstdio>

#include "bench/bench_util.hpp"
#include "capture/pixel_rays.hpp"
#include "sim/color_camera.hpp"
#include "sim/plant_generator.hpp"
#include "sim/ray_scene.hpp"
#include "sim/surroundings.hpp"
#include "sim/tof_sensor.hpp"
#include "sim/view_planner.hpp"

namespace plantrec::bench {

void benchSimulator(const BenchOptions& opt) {
  const GeneratedPlant plant = generatePlant(plantSpecies("sugarcane"), 1, 5.0);
  RayScene scene;
  scene.add(plant.model, SceneMount::Fixed);
  scene.add(makeSurroundings(Surroundings::Room, plant.model.mesh.bounds().min().z(), 1), SceneMount::Fixed);
  scene.commit();
  const TofSensor sensor{TofSensorModel{}};
  const auto& K = sensor.model().depth;
  const Eigen::Isometry3d T = lookAt({1.4, 0.2, 0.8}, {0, 0, 0.45});
  const auto rays = pixelRays(K);
  std::vector<Eigen::Vector3f> dirs(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) dirs[i] = T.rotation().cast<float>() * rays[i];
  std::vector<SurfaceHit> hits(rays.size());
  const Eigen::Vector3f origin = T.translation().cast<float>();

  // Raw: one ray per pixel through Embree, nothing else (the same packet path the sensor uses).
  const Timing raw = timeRepeated(opt.seconds, [&] {
#pragma omp parallel for schedule(dynamic, 4)
    for (int v = 0; v < K.height; ++v)
      scene.intersect(origin, dirs.data() + size_t(v) * K.width, size_t(K.width), 0.25f, 9.f, hits.data() + size_t(v) * K.width);
  });
  uint64_t frame = 0;
  const uint64_t rays_before = scene.raysCast();
  const Timing depth = timeRepeated(opt.seconds, [&] { sensor.render(scene, T, 1, frame++); });
  const double rays_per_frame = double(scene.raysCast() - rays_before) / double(frame);
  TofSensorModel daylight_model;
  daylight_model.setAmbientPreset("daylight");
  const TofSensor daylight{daylight_model};
  const Timing day = timeRepeated(opt.seconds, [&] { daylight.render(scene, T, 1, frame++); });
  const CameraIntrinsics C = sensor.model().color;
  const Timing color = timeRepeated(opt.seconds, [&] { renderColor(scene, C, T); });

  const double px = double(K.width) * K.height;
  const double raw_rays = px / raw.median;
  const double model_rays = rays_per_frame / depth.median;
  std::printf("\n## Simulator (sugarcane, %zu triangles + room; %d threads)\n\n", scene.triangleCount(), threads());
  std::printf("| what | per frame | frames/s | Mrays/s |\n|---|---|---|---|\n");
  std::printf("| raw Embree, 1 ray/pixel, 512x424 | %.2f ms | %.1f | %.1f |\n", 1e3 * raw.median, 1 / raw.median, raw_rays / 1e6);
  std::printf("| depth, full ToF model (%.2f rays/pixel: centres, corners at edges, lateral re-samples) | %.2f ms | %.1f | %.1f |\n",
              rays_per_frame / px, 1e3 * depth.median, 1 / depth.median, model_rays / 1e6);
  std::printf("| depth, full ToF model, daylight preset (ambient shot noise, speckle) | %.2f ms | %.1f | |\n",
              1e3 * day.median, 1 / day.median);
  std::printf("| colour 1920x1080, 1 ray/pixel + shading | %.2f ms | %.1f | %.1f |\n", 1e3 * color.median,
              1 / color.median, double(C.width) * C.height / color.median / 1e6);
  std::printf("\nray-cast rate while simulating / raw rate: %.2f (target >= 0.5)\n", model_rays / raw_rays);
  std::printf("full-model frame rate / raw 1-ray-per-pixel frame rate: %.2f\n", raw.median / depth.median);
  std::printf("depth frames/s: %.1f indoor, %.1f daylight (target >= 60 on 2 cores)\n", 1 / depth.median, 1 / day.median);
  benchSimulatorRealism(opt);
}

}  // namespace plantrec::bench
