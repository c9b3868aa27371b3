// A whole simulated recording: a plant in a scene, views planned, every frame rendered, written
// as the native scan folder that capture/ reads, plus groundtruth/.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "capture/scan.hpp"
#include "sim/plant_traits.hpp"
#include "sim/ray_scene.hpp"
#include "sim/surroundings.hpp"
#include "sim/tof_sensor_model.hpp"
#include "sim/view_planner.hpp"

namespace plantrec {

struct ScanSimulationOptions {
  TofSensorModel sensor;
  Surroundings surroundings = Surroundings::Floor;
  std::optional<OrbitPlan> orbit;          // one of orbit / turntable
  std::optional<TurntablePlan> turntable;
  bool registered_color = false;           // colour at depth resolution instead of raw 1920x1080
  bool write_known_poses = false;          // poses.txt (what a turntable rig or tracker knows)
  bool write_truth_images = true;          // groundtruth/depth (0.1 mm units) and object_id PNGs
  uint64_t seed = 1;
  std::function<void(int done, int total)> progress;
};

// The scene a simulation renders: the plant (object ids [plant_first, plant_end)), on a
// turntable disc for turntable plans, in its surroundings (floor at the plant's lowest point).
struct SimulationScene {
  std::unique_ptr<RayScene> scene;
  int plant_first = 0, plant_end = 0;
};
SimulationScene buildSimulationScene(const SurfaceModel& plant, const ScanSimulationOptions& options);

// A planned view: T_world_cam in the room, T_plant_cam in the plant's frame (the ground truth;
// the same for orbits), and the turntable's angle.
struct PlannedView {
  Eigen::Isometry3d T_world_cam, T_plant_cam;
  double turntable_angle = 0;
};
// Throws std::invalid_argument unless exactly one of orbit and turntable is set.
std::vector<PlannedView> planViews(const ScanSimulationOptions& options);

// The depth frames of every planned view (no colour, nothing written): what the sensor fit and
// the benchmark compare with a recording.
std::vector<cv::Mat> simulateDepthFrames(const SurfaceModel& plant, const ScanSimulationOptions& options);

// The scan metadata (intrinsics, extrinsic, range) of a recording by this sensor.
Scan simulatedScanMetadata(const TofSensorModel& sensor, bool registered_color);

// Renders and writes OUT/{scan.json, depth/, color/, poses.txt?} and OUT/groundtruth/
// {trajectory.log (camera-to-plant), mesh.glb, mesh.ply, traits.json?, depth/, object_id/}.
// Throws std::invalid_argument for an impossible plan, std::runtime_error when no view sees
// the plant (camera inside the mesh or facing away from everything).
Scan simulateScan(const SurfaceModel& plant, const PlantTraits* traits, const ScanSimulationOptions& options,
                  const std::filesystem::path& out);

}  // namespace plantrec
