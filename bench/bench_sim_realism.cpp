// Realism of the simulated Kinect v2: the depth-frame statistics of the real greenhouse
// recording (../shared/data/kinect-v2-greenhouse/stats.json) beside a simulation of that set-up
// with the daylight preset and the indoor one; and the sensor fit recovering known parameters.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bench/bench_util.hpp"
#include "capture/depth_statistics.hpp"
#include "sim/sensor_fit.hpp"

namespace plantrec::bench {
namespace {

constexpr double kTarget = 0.25;  // the realism issue: every statistic within 25 % of the real one

std::string fmt(const std::optional<double>& v, const char* f) {
  if (!v) return "-";
  char b[32];
  std::snprintf(b, sizeof b, f, *v);
  return b;
}

std::string off(const std::optional<double>& sim, const std::optional<double>& real) {
  if (!sim || !real) return sim.has_value() == real.has_value() ? "-" : "missing";
  char b[32];
  const double e = *sim / *real - 1;
  std::snprintf(b, sizeof b, "%+.0f %%%s", 100 * e, std::abs(e) <= kTarget ? "" : " (miss)");
  return b;
}

void printComparison(const DepthStatistics& real, const DepthStatistics& day, const DepthStatistics& indoor) {
  std::printf("| statistic | real Kinect v2, greenhouse | sim, daylight | off | sim, indoor preset |\n|---|---|---|---|---|\n");
  auto row = [&](const char* label, auto get, const char* f) {
    std::printf("| %s | %s | %s | %s | %s |\n", label, fmt(get(real), f).c_str(), fmt(get(day), f).c_str(),
                off(get(day), get(real)).c_str(), fmt(get(indoor), f).c_str());
  };
  using S = DepthStatistics;
  using O = std::optional<double>;
  row("valid share of all pixels", [](const S& s) { return O(s.valid_share); }, "%.3f");
  for (size_t b = 0; b < kNoiseBands.size(); ++b) {
    const std::string label = std::string("local noise, ") + kNoiseBands[b].key + " m (mm)";
    row(label.c_str(), [b](const S& s) { return s.local_noise_mm[b]; }, "%.1f");
  }
  row("discontinuity pixels, share of valid (%)", [](const S& s) { return O(100 * s.discontinuity_share); }, "%.2f");
  row("of them between (flying) (%)", [](const S& s) { return O(100 * s.flying_share); }, "%.1f");
  row("isolated valid pixels, share of valid (%)", [](const S& s) { return O(100 * s.isolated_share); }, "%.2f");
  std::printf("\nworst statistic, daylight sim against the real recording: %.0f %% off (target <= %.0f %%)\n",
              100 * worstRelativeError(day, real), 100 * kTarget);
}

// The fit on a simulated "recording" whose parameters are known.
void benchSensorFit(const RecordingSetup& setup, const SurfaceModel& plant) {
  TofSensorModel truth;
  truth.setAmbientPreset("daylight");
  truth.ambient = 600, truth.ambient_noise = 0.07, truth.min_snr = 1.6, truth.snr_spread = 1.0;
  RecordingSetup recorded = setup;
  recorded.seed = 7;  // other noise than the fit's simulations
  const DepthStatistics target = simulatedStatistics(plant, recordingSetupOptions(recorded, plant, truth));
  TofSensorModel start;
  start.setAmbientPreset("daylight");
  double seconds = 0;
  SensorFitResult fit;
  seconds = timeOnce([&] { fit = fitSensorModel(target, plant, recordingSetupOptions(setup, plant, start)); });
  std::printf("\n### The sensor fit on a simulated recording with known parameters (`plantrec stats --fit-sensor`)\n\n");
  std::printf("| parameter | true | start (daylight preset) | fitted |\n|---|---|---|---|\n");
  std::printf("| ambient | %.0f | %.0f | %.0f |\n", truth.ambient, start.ambient, fit.sensor.ambient);
  std::printf("| ambient_noise (m) | %.4f | %.4f | %.4f |\n", truth.ambient_noise, start.ambient_noise, fit.sensor.ambient_noise);
  std::printf("| min_snr | %.2f | %.2f | %.2f |\n", truth.min_snr, start.min_snr, fit.sensor.min_snr);
  std::printf("| snr_spread | %.2f | %.2f | %.2f |\n", truth.snr_spread, start.snr_spread, fit.sensor.snr_spread);
  std::printf("\n%d simulations in %.1f s; worst statistic of the fitted simulation %.0f %% off the recording's "
              "(start: %.0f %%)\n", fit.evaluations, seconds, 100 * worstRelativeError(fit.statistics, target),
              100 * worstRelativeError(simulatedStatistics(plant, recordingSetupOptions(setup, plant, start)), target));
}

}  // namespace

void benchSimulatorRealism(const BenchOptions&) {
  const std::filesystem::path real_path = std::filesystem::path(PLANTREC_SHARED_DATA) / "kinect-v2-greenhouse" / "stats.json";
  const RecordingSetup setup;
  const SurfaceModel plant = recordingSetupPlant(setup);
  TofSensorModel day, indoor;
  day.setAmbientPreset("daylight");
  const DepthStatistics sim_day = simulatedStatistics(plant, recordingSetupOptions(setup, plant, day));
  const DepthStatistics sim_indoor = simulatedStatistics(plant, recordingSetupOptions(setup, plant, indoor));
  std::printf("\n## Simulator realism: %s in the greenhouse scene, %d views 90 degrees apart, %.1f m away, camera %.2f m "
              "above the floor\n\n", setup.species.c_str(), setup.views, setup.distance, setup.camera_height);
  if (!std::filesystem::exists(real_path)) {
    std::printf("(%s absent: no real column; the simulated figures follow)\n\n", real_path.c_str());
    printComparison(sim_day, sim_day, sim_indoor);
  } else {
    printComparison(readDepthStatisticsJson(real_path.string()), sim_day, sim_indoor);
  }
  benchSensorFit(setup, plant);
}

}  // namespace plantrec::bench
