// Pairs against the noise each view shows: neighbouring pairs 30 degrees apart of 12-view
// greenhouse rings, from indoor light to daylight and beyond it (the noise scale), with each
// view's measured noise (capture/depth_smoothing.hpp, frameDepthNoise), the figures of the true
// pose — what a right alignment looks like at that noise —, where the registration ends when given
// the truth as its initial guess (the fine fit's own optimum, where the guess fits: no search can
// do better; a guess the verdict refuses, as a pepper's unconstrained turn, is searched from
// scratch), and how often the registration comes out right and accepted, or wrong and accepted.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "capture/median.hpp"
#include "eval/pose_error.hpp"
#include "fuse/reconstruction.hpp"
#include "fuse/view_preparation.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"

namespace plantrec::bench {
namespace {

constexpr double kRightDeg = 1.0, kRightMm = 5.0;  // the real-capture issue's pair target

struct NoiseCase {
  const char* ambient;
  double noise_scale;
};

ScanSimulationOptions noiseScanOptions(const char* species, const NoiseCase& c, uint64_t seed) {
  ScanSimulationOptions so;
  so.sensor.setAmbientPreset(c.ambient);
  so.sensor.noise_scale = c.noise_scale;
  so.surroundings = Surroundings::Greenhouse;
  so.seed = seed;
  OrbitPlan p;
  p.views_per_ring = 12;
  const bool small = std::string(species) == "pepper";
  p.ring_heights = {0.85};
  p.radius = small ? 1.1 : 1.3;
  p.look_at = Eigen::Vector3d(0, 0, small ? 0.3 : 0.45);
  so.orbit = p;
  return so;
}

double quantileOrNan(const std::vector<double>& v, double q) { return v.empty() ? NAN : quantile(v, q); }

struct NoiseRow {
  std::vector<double> noise_mm, inliers, normals, free_space, found_mm, from_truth_mm;
  int from_truth_right = 0;
  int pairs = 0, truth_accepted = 0, right_accepted = 0, wrong_accepted = 0, wrong = 0;
};

bool accepted(const RegistrationResult& r) { return usableVerdict(r); }

void measurePairs(const Scan& scan, const ReconstructionOptions& o, NoiseRow& row) {
  Reconstruction scratch;
  const detail::PreparedScan ps = detail::prepareViews(scan, o, scratch);
  const int n = int(ps.views.size());
  for (const auto& v : ps.views)
    if (v.noise) row.noise_mm.push_back(1000 * *v.noise);
  for (int i = 0; i < n; ++i) {
    const int j = (i + n - 1) % n;
    const auto &s = ps.views[size_t(i)], &t = ps.views[size_t(j)];
    const RegistrationInputs in = detail::pairInputs(scan, s, t);
    const Eigen::Isometry3d truth = scan.frames[size_t(j)].T_world_cam_truth->inverse() * *scan.frames[size_t(i)].T_world_cam_truth;
    const RegistrationResult at = assessPose(detail::registrationCloud(s), detail::registrationCloud(t), truth, o.registration, in);
    const RegistrationResult r = registerPair(detail::registrationCloud(s), detail::registrationCloud(t), o.registration, in);
    const PoseError e = poseError(r.T_target_source, truth);
    RegistrationInputs guessed = in;
    guessed.initial_guess = truth;
    const PoseError et = poseError(registerPair(detail::registrationCloud(s), detail::registrationCloud(t), o.registration, guessed).T_target_source, truth);
    row.found_mm.push_back(e.translation_mm), row.from_truth_mm.push_back(et.translation_mm);
    row.from_truth_right += et.rotation_deg <= kRightDeg && et.translation_mm <= kRightMm;
    const bool right = e.rotation_deg <= kRightDeg && e.translation_mm <= kRightMm;
    row.inliers.push_back(at.inlier_ratio), row.normals.push_back(at.normal_agreement), row.free_space.push_back(at.free_space_violation);
    ++row.pairs;
    row.truth_accepted += accepted(at);
    row.right_accepted += right && accepted(r);
    row.wrong += !right;
    row.wrong_accepted += !right && accepted(r);
  }
}

}  // namespace

void benchNoise(const BenchOptions& opt) {
  std::vector<NoiseCase> cases = {{"indoor", 1}, {"indoor", 3}, {"daylight", 1}, {"daylight", 3}, {"daylight", 6}};
  if (opt.quick) cases = {{"indoor", 1}, {"daylight", 3}};
  std::vector<const char*> species = {"sugarcane", "maize", "pepper"};
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "plantrec-bench-noise";
  std::printf("\n## Pairs against measured noise: 30 deg pairs of 12-view greenhouse rings, %d plant(s) of %zu species%s (%d threads)\n\n",
              opt.plants, species.size(),
              opt.calibrated_range_offset ? ", read with the range offset a leaf-grey board at the plant's distance calibrates" : "", threads());
  std::printf("| light, noise scale | view noise, median (p10-p90) | at the truth: inlier ratio median / p10 | normal agreement "
              "median / p10 | free space median / p90 | truth accepted | guessed the truth: right, median error | found: median "
              "error | right and accepted | wrong | wrong accepted |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  const ReconstructionOptions o;
  for (const NoiseCase& c : cases) {
    NoiseRow row;
    for (const char* sp : species)
      for (uint64_t seed = opt.seed; seed < opt.seed + uint64_t(opt.plants); ++seed) {
        const GeneratedPlant plant = generatePlant(plantSpecies(sp), seed);
        const std::filesystem::path dir = root / (std::string(sp) + std::to_string(seed));
        std::filesystem::remove_all(dir);
        const ScanSimulationOptions so = noiseScanOptions(sp, c, seed);
        Scan scan = simulateScan(plant.model, &plant.traits, so, dir);
        if (opt.calibrated_range_offset) scan.range_offset = cardRangeOffset(sp, so);
        measurePairs(scan, o, row);
        std::filesystem::remove_all(dir);
      }
    auto pct = [&](int k) { return 100.0 * k / std::max(1, row.pairs); };
    std::printf("| %s x%g | %.1f mm (%.1f-%.1f) | %.3f / %.3f | %.2f / %.2f | %.3f / %.3f | %.0f %% | %.0f %%, %.1f mm | %.1f mm "
                "| %.0f %% | %d | %d |\n",
                c.ambient, c.noise_scale, quantileOrNan(row.noise_mm, 0.5), quantileOrNan(row.noise_mm, 0.1), quantileOrNan(row.noise_mm, 0.9),
                quantileOrNan(row.inliers, 0.5), quantileOrNan(row.inliers, 0.1), quantileOrNan(row.normals, 0.5), quantileOrNan(row.normals, 0.1),
                quantileOrNan(row.free_space, 0.5), quantileOrNan(row.free_space, 0.9), pct(row.truth_accepted), pct(row.from_truth_right),
                quantileOrNan(row.from_truth_mm, 0.5), quantileOrNan(row.found_mm, 0.5), pct(row.right_accepted), row.wrong, row.wrong_accepted);
    std::fflush(stdout);
  }
  std::printf("\nthe real recording (../shared/data/kinect-v2-greenhouse/stats.json): 6.3 mm at 0.8-1.5 m; independent greenhouse-like "
              "scans: 6-9 mm\n");
}

}  // namespace plantrec::bench
