#include "sim/scan_simulation.hpp"

#include <stdexcept>

#include "capture/image_io.hpp"
#include "capture/ply_io.hpp"
#include "capture/trajectory.hpp"
#include "sim/color_camera.hpp"
#include "sim/ray_scene.hpp"
#include "sim/tof_sensor.hpp"

namespace plantrec {

namespace fs = std::filesystem;

namespace {

// A view in which less than this share of the pixels measure the plant is refused.
constexpr double kMinPlantShare = 0.002;

}  // namespace

std::vector<PlannedView> planViews(const ScanSimulationOptions& o) {
  if (o.orbit.has_value() == o.turntable.has_value())
    throw std::invalid_argument("simulation needs exactly one of an orbit plan and a turntable plan");
  std::vector<PlannedView> views;
  if (o.orbit) {
    for (const auto& T : planOrbit(*o.orbit, o.seed)) views.push_back({T, T, 0});
  } else {
    for (const auto& v : planTurntable(*o.turntable)) views.push_back({v.T_world_cam, v.T_plant_cam, v.angle});
  }
  return views;
}

SimulationScene buildSimulationScene(const SurfaceModel& plant, const ScanSimulationOptions& o) {
  SimulationScene s;
  s.scene = std::make_unique<RayScene>();
  const bool turntable = o.turntable.has_value();
  const Eigen::AlignedBox3f bounds = plant.mesh.bounds();
  const double floor_z = bounds.min().z() - (turntable ? 0.03 : 0.0);
  s.plant_first = s.scene->add(plant, turntable ? SceneMount::Turntable : SceneMount::Fixed);
  s.plant_end = s.plant_first + int(std::max<size_t>(1, plant.part_names.size()));
  if (turntable) {
    SurfaceModel disc;
    disc.addPart("turntable", makeTurntableDisc(0.2, bounds.min().z(), 0.03), {{0.1f, 0.1f, 0.1f}, 0.4f});
    s.scene->add(disc, SceneMount::Turntable);
  }
  const SurfaceModel room = makeSurroundings(o.surroundings, floor_z, o.seed);
  if (!room.mesh.triangles.empty()) s.scene->add(room, SceneMount::Fixed);
  s.scene->commit();
  return s;
}

std::vector<cv::Mat> simulateDepthFrames(const SurfaceModel& plant, const ScanSimulationOptions& o) {
  const std::vector<PlannedView> views = planViews(o);
  const TofSensor sensor(o.sensor);
  SimulationScene s = buildSimulationScene(plant, o);
  std::vector<cv::Mat> frames;
  for (size_t i = 0; i < views.size(); ++i) {
    s.scene->setTurntableAngle(views[i].turntable_angle);
    frames.push_back(sensor.render(*s.scene, views[i].T_world_cam, o.seed, i).depth);
  }
  return frames;
}

Scan simulatedScanMetadata(const TofSensorModel& m, bool registered_color) {
  Scan meta;
  meta.sensor = m.name + " (simulated by plantrec)";
  meta.depth_intrinsics = m.depth;
  meta.color_registered = registered_color;
  meta.color_intrinsics = registered_color ? m.depth : m.color;
  meta.T_depth_color = registered_color ? Eigen::Isometry3d::Identity() : m.T_color_depth.inverse();
  meta.min_depth = m.min_depth;
  meta.max_depth = m.max_depth;
  meta.mirrored = false;  // images as a pinhole camera sees them: x right, y down
  return meta;
}

Scan simulateScan(const SurfaceModel& plant, const PlantTraits* traits, const ScanSimulationOptions& o,
                  const fs::path& out) {
  const std::vector<PlannedView> views = planViews(o);
  const TofSensor sensor(o.sensor);
  const TofSensorModel& m = sensor.model();

  const bool turntable = o.turntable.has_value();
  SimulationScene sim_scene = buildSimulationScene(plant, o);
  RayScene& scene = *sim_scene.scene;
  const int plant_first = sim_scene.plant_first, plant_end = sim_scene.plant_end;

  Scan meta = simulatedScanMetadata(m, o.registered_color);
  meta.rig = turntable ? Rig::Turntable : (o.orbit->jitter_position > 0 || o.orbit->jitter_aim_deg > 0 ? Rig::Handheld : Rig::Orbit);
  fs::create_directories(out);
  ScanWriter writer(out, meta, ".jpg");
  const fs::path gt = out / "groundtruth";
  std::vector<Eigen::Isometry3d> truth;
  for (size_t i = 0; i < views.size(); ++i) {
    const PlannedView& view = views[i];
    scene.setTurntableAngle(view.turntable_angle);
    const DepthRender r = sensor.render(scene, view.T_world_cam, o.seed, i, RenderTruth::With);
    int plant_pixels = 0;
    for (int v = 0; v < r.object_id.rows; ++v)
      for (int u = 0; u < r.object_id.cols; ++u) {
        const int id = r.object_id.at<int>(v, u);
        plant_pixels += id >= plant_first && id < plant_end && r.depth.at<uint16_t>(v, u) != 0;
      }
    if (double(plant_pixels) < kMinPlantShare * double(r.object_id.total()))
      throw std::runtime_error("view " + std::to_string(i) + " sees almost none of the plant (" +
                               std::to_string(plant_pixels) + " pixels): the camera is inside the mesh, too close, "
                               "or facing away; check the plan's radius, heights and look-at point");
    Frame f;
    f.index = int(i);
    f.timestamp = double(i) / 30.0;
    f.depth = r.depth;
    if (o.registered_color) f.color = renderColor(scene, m.depth, view.T_world_cam);
    else f.color = renderColor(scene, m.color, view.T_world_cam * m.T_color_depth.inverse());
    if (o.write_known_poses) f.T_world_cam = view.T_plant_cam;
    writer.add(f);
    truth.push_back(view.T_plant_cam);
    if (o.write_truth_images) {
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", i);
      cv::Mat d16, ids;
      r.truth.convertTo(d16, CV_16UC1, 10000.0);  // 0.1 mm units
      r.object_id.convertTo(ids, CV_16UC1, 1.0, 1.0);  // 0 = nothing, else object id + 1
      writeImageAtomic(gt / "depth" / name, d16);
      writeImageAtomic(gt / "object_id" / name, ids);
    }
    if (o.progress) o.progress(int(i) + 1, int(views.size()));
  }
  writeRedwoodLog(gt / "trajectory.log", truth);
  writeGlb(gt / "mesh.glb", plant);
  writePlyMesh(gt / "mesh.ply", plant.mesh, "plant (z up, the soil's centre at the origin)");
  if (traits) writeTraitsJson(gt / "traits.json", *traits);
  return writer.finish();
}

}  // namespace plantrec
