#include "sim/sensor_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/plant_generator.hpp"

namespace plantrec {
namespace {

constexpr double kShareFloor = 1e-4;      // shares below this count as this (log of 0)
constexpr double kMissingBandPenalty = 1; // log-ratio of a band that only one side has
// The mismatch is the worst squared log-ratio plus this share of their sum: the benchmark's
// criterion is the worst statistic, the sum breaks ties and keeps the rest close.
constexpr double kSumWeight = 0.2;

// Log-ratios of every compared statistic.
std::vector<double> logRatios(const DepthStatistics& s, const DepthStatistics& t) {
  auto lr = [](double a, double b) { return std::log(std::max(a, kShareFloor) / std::max(b, kShareFloor)); };
  std::vector<double> r{lr(s.valid_share, t.valid_share), lr(s.discontinuity_share, t.discontinuity_share),
                        lr(s.flying_share, t.flying_share), lr(s.isolated_share, t.isolated_share)};
  for (size_t b = 0; b < kNoiseBands.size(); ++b) {
    const auto &x = s.local_noise_mm[b], &y = t.local_noise_mm[b];
    if (x && y) r.push_back(std::log(*x / *y));
    else if (x.has_value() != y.has_value()) r.push_back(kMissingBandPenalty);
  }
  return r;
}

// The parameters searched, in the space the search steps in.
// log ambient, log ambient_noise, min_snr, log snr_spread.
constexpr int kParameters = 4;
using Point = std::array<double, kParameters>;

Point toPoint(const TofSensorModel& m) {
  return {std::log(std::max(m.ambient, 1.0)), std::log(std::max(m.ambient_noise, 1e-4)), m.min_snr,
          std::log(m.snr_spread)};
}

TofSensorModel fromPoint(TofSensorModel m, const Point& p) {
  m.ambient = std::min(1e7, std::exp(p[0]));
  m.ambient_noise = std::min(10.0, std::exp(p[1]));
  m.min_snr = std::clamp(p[2], 0.0, 100.0);
  m.snr_spread = std::clamp(std::exp(p[3]), 0.01, 100.0);
  return m;
}

}  // namespace

double statisticsMismatch(const DepthStatistics& s, const DepthStatistics& t) {
  double sum = 0, worst = 0;
  for (double r : logRatios(s, t)) sum += r * r, worst = std::max(worst, r * r);
  return worst + kSumWeight * sum;
}

double worstRelativeError(const DepthStatistics& s, const DepthStatistics& t) {
  double worst = 0;
  for (double r : logRatios(s, t)) worst = std::max(worst, std::abs(std::exp(r) - 1));
  return worst;
}

SurfaceModel recordingSetupPlant(const RecordingSetup& setup) {
  return generatePlant(plantSpecies(setup.species), setup.plant_seed).model;
}

ScanSimulationOptions recordingSetupOptions(const RecordingSetup& setup, const SurfaceModel& plant,
                                            const TofSensorModel& sensor) {
  if (setup.views < 1 || setup.views > 360) throw std::invalid_argument("recording set-up: views must be in [1, 360]");
  if (!(setup.distance > 0.3 && setup.distance < 10)) throw std::invalid_argument("recording set-up: distance must be in (0.3, 10) m");
  if (!(setup.camera_height > 0 && setup.camera_height < 5)) throw std::invalid_argument("recording set-up: camera height must be in (0, 5) m");
  const double floor_z = plant.mesh.bounds().min().z();  // the plant's frame has the soil at 0, the pot below
  ScanSimulationOptions o;
  o.sensor = sensor;
  o.surroundings = setup.surroundings;
  o.seed = setup.seed;
  OrbitPlan p;
  p.views_per_ring = setup.views;
  p.ring_heights = {floor_z + setup.camera_height};
  p.radius = setup.distance;
  p.look_at.z() = floor_z + setup.look_at_height;
  o.orbit = p;
  return o;
}

DepthStatistics simulatedStatistics(const SurfaceModel& plant, const ScanSimulationOptions& scene) {
  DepthStatisticsAccumulator acc;
  for (const cv::Mat& d : simulateDepthFrames(plant, scene)) acc.add(d, 1000);
  return acc.result();
}

SensorFitResult fitSensorModel(const DepthStatistics& target, const SurfaceModel& plant, const ScanSimulationOptions& scene,
                               const SensorFitOptions& o, const std::function<void(int, double)>& progress) {
  SensorFitResult best;
  ScanSimulationOptions trial = scene;
  auto evaluate = [&](const Point& p, SensorFitResult& r) {
    trial.sensor = fromPoint(scene.sensor, p);
    r.sensor = trial.sensor;
    r.statistics = simulatedStatistics(plant, trial);
    r.mismatch = statisticsMismatch(r.statistics, target);
    if (progress) progress(best.evaluations + 1, std::min(best.evaluations ? best.mismatch : r.mismatch, r.mismatch));
    return r.mismatch;
  };
  Point x = toPoint(scene.sensor);
  evaluate(x, best);
  best.evaluations = 1;
  const Point step0{std::log(o.ambient_step), std::log(o.noise_step), o.snr_step, std::log(o.spread_step)};
  Point step = step0;
  for (int halvings = 0; halvings <= o.halvings && best.evaluations < o.max_evaluations;) {
    bool improved = false;
    for (size_t k = 0; k < kParameters && best.evaluations < o.max_evaluations; ++k)
      for (double sign : {1.0, -1.0}) {
        Point y = x;
        y[k] += sign * step[k];
        SensorFitResult r;
        evaluate(y, r);
        r.evaluations = ++best.evaluations;
        if (r.mismatch < best.mismatch) {
          best = r, x = y, improved = true;
          break;
        }
        if (best.evaluations >= o.max_evaluations) break;
      }
    if (!improved) {
      for (double& s : step) s *= 0.5;
      ++halvings;
    }
  }
  return best;
}

}  // namespace plantrec
