// A simulator fitted to the user's own camera: searches the ambient-light parameters of the
// sensor model (ambient level, noise gain, speckle threshold and its spread) so that a simulation of a scene
// like the recording's reproduces the recording's depth statistics (capture/depth_statistics).
#pragma once

#include <functional>
#include <string>

#include "capture/depth_statistics.hpp"
#include "sim/scan_simulation.hpp"

namespace plantrec {

// How far simulated statistics are from a target, over the log-ratios of the valid,
// discontinuity, flying and isolated shares and of the local noise in every band both have
// (a band only one of them has counts as a log-ratio of 1): the worst squared log-ratio plus
// a fifth of their sum. 0 = identical.
double statisticsMismatch(const DepthStatistics& simulated, const DepthStatistics& target);

// The largest |relative error| over the same statistics (the benchmark's "within 25 %").
double worstRelativeError(const DepthStatistics& simulated, const DepthStatistics& target);

// A recording's set-up, as the sensor fit and the benchmark simulate it: the defaults are the
// real greenhouse recording of ../shared/data/kinect-v2-greenhouse (4 views 90° apart, plant
// about 1.1 m away, camera 0.85 m above a concrete floor, poles, a bench, a person).
struct RecordingSetup {
  std::string species = "pepper";
  uint64_t plant_seed = 1;
  Surroundings surroundings = Surroundings::Greenhouse;
  int views = 4;
  double distance = 1.1;        // m, camera to plant axis
  double camera_height = 0.85;  // m above the floor
  double look_at_height = 0.85; // m above the floor: aimed level (the recording sees the floor from 1.5 m on)
  uint64_t seed = 1;
};
// The plant of the set-up (generated) and the simulation options that view it with `sensor`.
SurfaceModel recordingSetupPlant(const RecordingSetup& setup);
ScanSimulationOptions recordingSetupOptions(const RecordingSetup& setup, const SurfaceModel& plant,
                                            const TofSensorModel& sensor);

DepthStatistics simulatedStatistics(const SurfaceModel& plant, const ScanSimulationOptions& scene);

struct SensorFitOptions {
  int halvings = 4;          // the pattern search stops after this many step halvings
  int max_evaluations = 80;  // or after this many simulations
  // Initial steps: factors for ambient and ambient_noise (searched in log space), absolute for min_snr.
  double ambient_step = 2.0, noise_step = 1.6, snr_step = 1.0, spread_step = 1.6;  // spread: a factor
};

struct SensorFitResult {
  TofSensorModel sensor;       // the start model with the fitted ambient parameters
  DepthStatistics statistics;  // of the simulation with them
  double mismatch = 0;
  int evaluations = 0;
};

// Pattern search (compass search, Kolda, Lewis & Torczon 2003) from `scene.sensor`; every
// simulation uses the scene's seed, so the objective is deterministic. `progress` gets the
// evaluation count and the best mismatch so far.
SensorFitResult fitSensorModel(const DepthStatistics& target, const SurfaceModel& plant, const ScanSimulationOptions& scene,
                               const SensorFitOptions& options = {},
                               const std::function<void(int, double)>& progress = nullptr);

}  // namespace plantrec
