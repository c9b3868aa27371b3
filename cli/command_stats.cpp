// plantrec stats SCAN: the depth-frame statistics that tell a real Kinect v2 recording from a
// clean simulation (capture/depth_statistics.hpp), and --fit-sensor: a sensor preset whose
// simulation of a similar scene reproduces them (sim/sensor_fit.hpp).
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "capture/atomic_file.hpp"
#include "capture/depth_statistics.hpp"
#include "cli/commands.hpp"
#include "sim/sensor_fit.hpp"

namespace plantrec::cli {
namespace {

struct StatsArgs {
  ScanArgument scan;
  bool json = false;
  std::string fit_output, start = "daylight", sensor, scene = "greenhouse";
  RecordingSetup setup;
  int max_evaluations = SensorFitOptions{}.max_evaluations;
};

// A scan folder, or a statistics JSON as `stats --json` writes it (a recording whose frames
// cannot be shared, like ../shared/data/kinect-v2-greenhouse/stats.json).
DepthStatistics statisticsOf(const StatsArgs& a) {
  if (std::filesystem::is_regular_file(a.scan.folder) && std::filesystem::path(a.scan.folder).extension() == ".json")
    return readDepthStatisticsJson(a.scan.folder);
  const Scan scan = a.scan.open();
  DepthStatisticsAccumulator acc;
  for (size_t i = 0; i < scan.frames.size(); ++i) {
    const Frame f = loadFrame(scan, i);
    acc.add(f.depth, f.depth_scale);
  }
  return acc.result();
}

std::string cell(const std::optional<double>& v, const char* fmt) {
  if (!v) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

// One row per statistic; a column per set of statistics.
void printTable(const std::vector<std::string>& names, const std::vector<const DepthStatistics*>& cols) {
  std::printf("| statistic |");
  for (const auto& n : names) std::printf(" %s |", n.c_str());
  std::printf("\n|---|");
  for (size_t i = 0; i < names.size(); ++i) std::printf("---|");
  std::printf("\n");
  auto row = [&](const char* label, auto value, const char* fmt) {
    std::printf("| %s |", label);
    for (const auto* s : cols) std::printf(" %s |", cell(value(*s), fmt).c_str());
    std::printf("\n");
  };
  row("valid share of all pixels", [](const DepthStatistics& s) { return std::optional<double>(s.valid_share); }, "%.3f");
  for (size_t b = 0; b < kNoiseBands.size(); ++b) {
    const std::string label = std::string("local noise, ") + kNoiseBands[b].key + " m (mm)";
    row(label.c_str(), [b](const DepthStatistics& s) { return s.local_noise_mm[b]; }, "%.1f");
  }
  row("discontinuity pixels, share of valid", [](const DepthStatistics& s) { return std::optional<double>(100 * s.discontinuity_share); }, "%.1f %%");
  row("of them between (flying)", [](const DepthStatistics& s) { return std::optional<double>(100 * s.flying_share); }, "%.0f %%");
  row("isolated valid pixels, share of valid", [](const DepthStatistics& s) { return std::optional<double>(100 * s.isolated_share); }, "%.2f %%");
}

void runFit(const StatsArgs& a, const DepthStatistics& target) {
  TofSensorModel start;
  if (!a.sensor.empty()) start = readSensorPreset(a.sensor);  // its own ambient block
  else start.setAmbientPreset(a.start);
  RecordingSetup setup = a.setup;
  setup.surroundings = surroundingsFromName(a.scene);
  const SurfaceModel plant = recordingSetupPlant(setup);
  SensorFitOptions o;
  o.max_evaluations = a.max_evaluations;
  const bool terminal = isatty(fileno(stderr));
  const SensorFitResult fit = fitSensorModel(target, plant, recordingSetupOptions(setup, plant, start), o, [&](int n, double m) {
    if (quiet()) return;
    if (terminal) std::fprintf(stderr, "\r  simulation %d/%d, mismatch %.4f", n, o.max_evaluations, m);
    else if (n % 10 == 0) std::fprintf(stderr, "  simulation %d, mismatch %.4f\n", n, m);
  });
  if (terminal && !quiet()) std::fprintf(stderr, "\n");
  TofSensorModel fitted = fit.sensor;
  fitted.name = start.name + " (fitted by plantrec stats)";
  writeSensorPreset(a.fit_output, fitted);
  if (a.json) return;
  std::printf("\nfitted over %d simulations of %s (%d views, %.2f m away, camera %.2f m high, %s scene):\n",
              fit.evaluations, setup.species.c_str(), setup.views, setup.distance, setup.camera_height, a.scene.c_str());
  std::printf("  ambient %.1f, ambient_noise %.4f, min_snr %.2f, snr_spread %.2f; mismatch %.4f, worst statistic off by %.0f %%\n",
              fitted.ambient, fitted.ambient_noise, fitted.min_snr, fitted.snr_spread, fit.mismatch, 100 * worstRelativeError(fit.statistics, target));
  printTable({"recording", "fitted simulation"}, {&target, &fit.statistics});
  std::printf("wrote %s (use it with: plantrec simulate --sensor %s)\n", a.fit_output.c_str(), a.fit_output.c_str());
}

void runStats(const StatsArgs& a) {
  if (!a.fit_output.empty()) refuseOutputOverInput(a.fit_output, a.scan.folder);
  const DepthStatistics s = statisticsOf(a);
  if (a.json) std::cout << depthStatisticsToJson(s);
  else {
    if (s.frames > 0) std::printf("%s: %zu frames\n", a.scan.folder.c_str(), s.frames);
    else std::printf("%s: statistics as recorded (no frames here)\n", a.scan.folder.c_str());
    printTable({"scan"}, {&s});
  }
  if (!a.fit_output.empty()) runFit(a, s);
}

}  // namespace

void addStatsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("stats", "depth-frame statistics (valid share, local noise, flying and isolated pixels) "
                                          "to compare a recording with a simulation; --fit-sensor fits a sensor preset to them");
  static StatsArgs a;
  a.scan.addTo(cmd);
  cmd->add_flag("--json", a.json, "print one JSON object (valid_share, local_noise_mm, discontinuity_share, flying_share, isolated_share)");
  cmd->add_option("--fit-sensor", a.fit_output, "write a sensor preset (JSON) whose simulation reproduces these statistics");
  cmd->add_option("--fit-start", a.start, "fit: ambient light to start from (indoor, daylight), unless --fit-base gives a preset")->capture_default_str();
  cmd->add_option("--fit-base", a.sensor, "fit: sensor preset to start from (default: built-in Kinect v2)");
  cmd->add_option("--fit-species", a.setup.species, "fit: plant of the simulated scene")->capture_default_str();
  cmd->add_option("--fit-scene", a.scene, "fit: surroundings of the simulated scene")->capture_default_str();
  cmd->add_option("--fit-views", a.setup.views, "fit: views around the plant")->capture_default_str()->check(CLI::Range(1, 360));
  cmd->add_option("--fit-distance", a.setup.distance, "fit: camera to plant, m")->capture_default_str()->check(finiteIn(0.5, 4.5));
  cmd->add_option("--fit-camera-height", a.setup.camera_height, "fit: camera above the floor, m")->capture_default_str()->check(finiteIn(0.1, 4.0));
  cmd->add_option("--fit-look-at", a.setup.look_at_height, "fit: height the camera aims at, m above the floor")->capture_default_str()->check(finiteIn(0.0, 4.0));
  cmd->add_option("--fit-evaluations", a.max_evaluations, "fit: at most this many simulations")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->callback([] { runStats(a); });
}

}  // namespace plantrec::cli
