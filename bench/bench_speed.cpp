// Where the time of a reconstruction goes (the speed issue's targets): per preprocessing stage
// per frame, one pair with global search, and a whole 24-view reconstruction stage by stage, on a
// clean and a daylight-greenhouse scan. Times are medians on this machine, beside the targets.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/bench_util.hpp"
#include "capture/depth_smoothing.hpp"
#include "capture/view_preprocessing.hpp"
#include "fuse/reconstruction.hpp"
#include "fuse/view_preparation.hpp"
#include "register/registration.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"

namespace plantrec::bench {
namespace {

// The speed issue's targets, on 2 cores.
constexpr double kTargetPreprocessMs = 15;        // per frame
constexpr double kTargetPairMs = 50;              // ~10k-point plant views, global search
constexpr double kTargetCleanReconstructionS = 3;  // 24 views -> mesh + cloud + report
constexpr double kTargetNoisyReconstructionS = 6;
constexpr double kTargetCliPairMs = 150;           // `plantrec register SCAN --pair I J`, the whole call
constexpr int kCliRuns = 5;

struct SpeedScan {
  const char* name;
  Surroundings scene;
  bool daylight;
};

Scan simulateTwoRings(const SpeedScan& c, const GeneratedPlant& plant, uint64_t seed, const std::filesystem::path& dir) {
  ScanSimulationOptions so;
  so.surroundings = c.scene;
  so.seed = seed;
  if (c.daylight) so.sensor.setAmbientPreset("daylight");
  OrbitPlan p;
  p.views_per_ring = 12;
  p.ring_heights = {0.6, 1.2};
  so.orbit = p;
  std::filesystem::remove_all(dir);
  return simulateScan(plant.model, &plant.traits, so, dir);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

using StageSums = std::vector<std::pair<std::string, double>>;  // stage name, seconds, in first-seen order

void addStageTimes(const std::vector<StageTime>& times, StageSums& sums) {
  for (const StageTime& st : times) {
    auto it = std::find_if(sums.begin(), sums.end(), [&](const auto& s) { return s.first == st.stage; });
    if (it == sums.end()) sums.emplace_back(st.stage, st.seconds);
    else it->second += st.seconds;
  }
}

// Each stage of preprocessView, timed on its own over every frame (the reconstruction's options).
void preprocessingStages(const Scan& scan, const ViewPreprocessingOptions& o) {
  const char* names[] = {"load (depth + colour PNG)", "flying pixels", "depth noise", "depth smoothing", "depth to cloud",
                         "plane removal", "voxel grid", "outlier removal", "normals (scene)", "aimed-at object",
                         "whole preprocessView"};
  constexpr size_t kStages = std::size(names);
  std::vector<std::vector<double>> ms(kStages);
  size_t points = 0;
  for (size_t i = 0; i < scan.frames.size(); ++i) {
    Frame f;
    ms[0].push_back(1e3 * timeOnce([&] { f = loadFrame(scan, i); }));
    Frame g = f;
    ms[1].push_back(1e3 * timeOnce([&] { g.depth = removeFlyingPixels(f.depth, f.depth_scale, o.flying); }));
    DepthToCloudOptions d;
    d.min_depth = scan.min_depth;
    d.max_depth = o.max_depth.value_or(scan.max_depth);
    std::optional<double> noise;
    ms[2].push_back(1e3 * timeOnce([&] { noise = frameDepthNoise(f.depth, f.depth_scale, d.min_depth, d.max_depth); }));
    const bool smooth = noise && *noise >= o.depth_smoothing_min_noise && o.depth_smoothing_in_sigmas > 0;
    ms[3].push_back(smooth ? 1e3 * timeOnce([&] { g.depth = smoothDepth(g.depth, f.depth_scale, o.depth_smoothing_in_sigmas * *noise); })
                           : 0.0);
    PointCloud c;
    ms[4].push_back(1e3 * timeOnce([&] { c = depthToCloud(g, scan, d); }));
    ms[5].push_back(1e3 * timeOnce([&] { c = removeDominantPlane(c, o.plane_distance).remaining; }));
    ms[6].push_back(1e3 * timeOnce([&] { c = voxelDownsample(c, o.voxel_size); }));
    ms[7].push_back(1e3 * timeOnce([&] { c = removeStatisticalOutliers(c, o.outlier_k, o.outlier_alpha); }));
    ms[8].push_back(1e3 * timeOnce([&] { estimateNormals(c, o.normal_radius, Eigen::Vector3f::Zero()); }));
    ms[9].push_back(1e3 * timeOnce([&] { c = keepAimedCluster(c, o.isolation_gap, o.isolation_merge_gap); }));
    points += c.size();
    ViewPreprocessingReport report;
    ms[10].push_back(1e3 * timeOnce([&] { (void)preprocessView(f, scan, o, &report); }));
  }
  std::printf("| stage | median per frame | max |\n|---|---|---|\n");
  for (size_t s = 0; s < kStages; ++s)
    std::printf("| %s | %.1f ms | %.1f ms |\n", names[s], median(ms[s]), *std::max_element(ms[s].begin(), ms[s].end()));
  std::printf("plant points per view after preprocessing: %zu (mean); target: preprocessing <= %.0f ms per frame\n\n",
              points / std::max<size_t>(1, scan.frames.size()), kTargetPreprocessMs);
}

// Neighbouring views of the first ring (30° apart) registered as the reconstruction does (on
// their surroundings where they keep any), but without the initial guess: the global search.
void pairTimes(const Scan& scan, const ReconstructionOptions& o) {
  Reconstruction scratch;
  const detail::PreparedScan ps = detail::prepareViews(scan, o, scratch);
  std::vector<double> ms;
  StageSums stages;  // summed over the pairs
  size_t points = 0;
  for (size_t i = 0; i + 1 < 12 && i + 1 < ps.views.size(); ++i) {
    const auto in = detail::pairInputs(scan, ps.views[i + 1], ps.views[i]);
    const PointCloud &source = detail::registrationCloud(ps.views[i + 1]), &target = detail::registrationCloud(ps.views[i]);
    RegistrationResult r;
    ms.push_back(1e3 * timeOnce([&] { r = registerPair(source, target, o.registration, in); }));
    points += target.size();
    addStageTimes(r.times, stages);
  }
  std::printf("| pairs 30 deg apart, global search (%zu, ~%zu points per view) | median %.0f ms | max %.0f ms | target %.0f ms |\n",
              ms.size(), points / std::max<size_t>(1, ms.size()), median(ms), *std::max_element(ms.begin(), ms.end()),
              kTargetPairMs);
  std::printf("|---|---|---|---|\n");
  for (const auto& [stage, s] : stages)
    std::printf("| %s | mean %.1f ms | | |\n", stage.c_str(), 1e3 * s / double(std::max<size_t>(1, ms.size())));
  std::printf("\n");
}

// Where the pairs' time went: each registration stage summed over every pair the reconstruction
// registered (kept or rejected; thread time, so it exceeds the wall time of the parallel stages).
void pairStageSums(const Reconstruction& rec) {
  StageSums sums;
  size_t pairs = 0, at_guess = 0;
  long iterations = 0;
  auto add = [&](const ReconstructionEdge& e) {
    ++pairs;
    iterations += e.pairwise.iterations;
    at_guess += e.pairwise.hypothesis == HypothesisSource::InitialGuess;
    addStageTimes(e.pairwise.times, sums);
  };
  for (const auto& e : rec.edges) add(e);
  for (const auto& e : rec.rejected) add(e);
  std::printf("| registration stage, summed over the %zu pairs | seconds |\n|---|---|\n", pairs);
  for (const auto& [stage, s] : sums) std::printf("| %s | %.2f |\n", stage.c_str(), s);
  std::printf("%zu of the %zu pairs refined from their guess; %.1f ICP iterations per pair\n\n", at_guess, pairs,
              double(iterations) / double(std::max<size_t>(1, pairs)));
}

void reconstructionStages(const Scan& scan, const ReconstructionOptions& o, double target_s) {
  Reconstruction rec;
  const double total = timeOnce([&] { rec = reconstructScan(scan, o); });
  int registered = 0;
  for (bool r : rec.registered) registered += r;
  std::printf("| stage | seconds |\n|---|---|\n");
  for (const auto& s : rec.times) std::printf("| %s | %.2f |\n", s.stage.c_str(), s.seconds);
  std::printf("| **total** (%d/%zu views registered) | **%.2f** (target %.0f) |\n\n", registered, scan.frames.size(), total,
              target_s);
  pairStageSums(rec);
}

// The whole `plantrec` call, process start included (the binary built beside this one): startup
// alone (--version) and a pair registered from the scan folder, median of kCliRuns each; and, once,
// the whole reconstruction as a user runs it (mesh, cloud, report with pictures, traits), its
// ground truth moved aside so that no evaluation or ceiling is added to it.
void cliCalls(const std::filesystem::path& scan_dir, double reconstruction_target_s) {
  auto once = [](const std::string& args) {
    return timeOnce([&] {
      if (std::system((std::string("'") + PLANTREC_BINARY + "' " + args + " > /dev/null 2>&1").c_str()) != 0)
        std::fprintf(stderr, "bench speed: plantrec %s failed\n", args.c_str());
    });
  };
  auto timed = [&](const std::string& args) {
    std::vector<double> ms;
    for (int k = 0; k < kCliRuns; ++k) ms.push_back(1e3 * once(args));
    return median(ms);
  };
  std::printf("| plantrec call | ms | target |\n|---|---|---|\n");
  std::printf("| --version (the process starting; median of %d) | %.0f | |\n", kCliRuns, timed("--version"));
  std::printf("| register SCAN --pair 1 0 (median of %d) | %.0f | %.0f |\n", kCliRuns,
              timed("register '" + scan_dir.string() + "' --pair 1 0"), kTargetCliPairMs);
  const std::filesystem::path truth = scan_dir.string() + "-groundtruth", out = scan_dir.string() + "-reconstruction";
  const bool has_truth = std::filesystem::is_directory(scan_dir / "groundtruth");
  if (has_truth) std::filesystem::rename(scan_dir / "groundtruth", truth);
  const double s = once("reconstruct '" + scan_dir.string() + "' -o '" + out.string() + "'");
  if (has_truth) std::filesystem::rename(truth, scan_dir / "groundtruth");
  std::filesystem::remove_all(out);
  std::printf("| reconstruct SCAN -o OUT (once, no ground truth) | %.0f | %.0f |\n\n", 1e3 * s, 1e3 * reconstruction_target_s);
}

// Growth (the speed issue): a pair's time against the points per view, and a reconstruction's
// against the number of views. The views' points are set by the sensor's resolution (the same
// field of view, pixels scaled by kResolutionScales: ~5k, ~20k and ~75k plant points per view),
// the views by the orbit. Pairs: views 1 -> 0 of a 30° ring, global search, median of
// kGrowthPairRuns; reconstructions timed once.
constexpr double kResolutionScales[] = {0.7, 1.4, 3.15};
constexpr int kGrowthPairRuns = 3;
struct GrowthOrbit {
  int views_per_ring;
  std::vector<double> rings;
};

Scan simulateGrowthScan(const GeneratedPlant& plant, uint64_t seed, double resolution, const GrowthOrbit& g,
                        const std::filesystem::path& dir) {
  ScanSimulationOptions so;
  so.seed = seed;
  CameraIntrinsics& K = so.sensor.depth;
  K.width = int(std::lround(K.width * resolution)), K.height = int(std::lround(K.height * resolution));
  K.fx *= resolution, K.fy *= resolution, K.cx = resolution * (K.cx + 0.5) - 0.5, K.cy = resolution * (K.cy + 0.5) - 0.5;
  OrbitPlan p;
  p.views_per_ring = g.views_per_ring;
  p.ring_heights = g.rings;
  so.orbit = p;
  std::filesystem::remove_all(dir);
  return simulateScan(plant.model, &plant.traits, so, dir);
}

void pairGrowth(const GeneratedPlant& plant, uint64_t seed, const std::filesystem::path& root) {
  std::printf("| pair 30 deg apart, global search (median of %d) | points per view | ms | ms per 1k points |\n|---|---|---|---|\n",
              kGrowthPairRuns);
  for (double scale : kResolutionScales) {
    const Scan scan = simulateGrowthScan(plant, seed, scale, {12, {0.6}}, root / "growth-pair");
    ReconstructionOptions o;
    o.registration.seed = seed;
    Reconstruction scratch;
    const detail::PreparedScan ps = detail::prepareViews(scan, o, scratch);
    const auto in = detail::pairInputs(scan, ps.views[1], ps.views[0]);
    const PointCloud &source = detail::registrationCloud(ps.views[1]), &target = detail::registrationCloud(ps.views[0]);
    std::vector<double> ms;
    for (int k = 0; k < kGrowthPairRuns; ++k) ms.push_back(1e3 * timeOnce([&] { (void)registerPair(source, target, o.registration, in); }));
    const size_t points = (source.size() + target.size()) / 2;
    std::printf("| %dx%d sensor | %zu | %.0f | %.1f |\n", scan.depth_intrinsics.width, scan.depth_intrinsics.height, points,
                median(ms), median(ms) / (1e-3 * double(points)));
    std::filesystem::remove_all(root / "growth-pair");
  }
  std::printf("\n");
}

void reconstructionGrowth(const GeneratedPlant& plant, uint64_t seed, const std::filesystem::path& root) {
  const GrowthOrbit orbits[] = {{8, {0.6}}, {12, {0.6, 1.2}}, {24, {0.4, 0.8, 1.2}}};
  std::printf("| reconstruction (clean, floor) | views registered | pairs tried | seconds | seconds per view |\n"
              "|---|---|---|---|---|\n");
  for (const GrowthOrbit& g : orbits) {
    const Scan scan = simulateGrowthScan(plant, seed, 1.0, g, root / "growth-scan");
    ReconstructionOptions o;
    o.registration.seed = seed;
    Reconstruction rec;
    const double s = timeOnce([&] { rec = reconstructScan(scan, o); });
    int registered = 0;
    for (bool r : rec.registered) registered += r;
    std::printf("| %zu views, %zu ring%s of %d | %d/%zu | %zu | %.2f | %.3f |\n", scan.frames.size(), g.rings.size(),
                g.rings.size() > 1 ? "s" : "", g.views_per_ring, registered, scan.frames.size(), rec.edges.size() + rec.rejected.size(), s,
                s / double(scan.frames.size()));
    std::filesystem::remove_all(root / "growth-scan");
  }
  std::printf("\n");
}

}  // namespace

void benchSpeed(const BenchOptions& opt) {
  const std::vector<SpeedScan> scans{{"sugarcane 2x12, floor", Surroundings::Floor, false},
                                     {"sugarcane 2x12, greenhouse daylight", Surroundings::Greenhouse, true}};
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "plantrec-bench-speed";
  const GeneratedPlant plant = generatePlant(plantSpecies("sugarcane"), opt.seed + 30);
  for (const SpeedScan& c : scans) {
    if (std::string(c.name).find(opt.filter) == std::string::npos) continue;
    const Scan scan = simulateTwoRings(c, plant, opt.seed, root / c.name);
    ReconstructionOptions o;
    o.registration.seed = opt.seed;
    o.preprocessing.max_depth = o.max_depth;
    std::printf("\n## Speed: %s (%zu views, %d threads)\n\n", c.name, scan.frames.size(), threads());
    preprocessingStages(scan, o.preprocessing);
    pairTimes(scan, o);
    const double target_s = c.daylight ? kTargetNoisyReconstructionS : kTargetCleanReconstructionS;
    reconstructionStages(scan, o, target_s);
    cliCalls(root / c.name, target_s);
    std::filesystem::remove_all(root / c.name);
  }
  if (std::string("growth").find(opt.filter) != std::string::npos) {
    std::printf("\n## Speed: growth with points per view and views (sugarcane, floor, %d threads)\n\n", threads());
    pairGrowth(plant, opt.seed, root);
    reconstructionGrowth(plant, opt.seed, root);
  }
}

}  // namespace plantrec::bench
