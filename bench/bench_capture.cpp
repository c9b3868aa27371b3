// Real-looking captures (the daylight preset, greenhouse and clutter scenes, a broadleaf plant
// beside the grasses): how often neighbouring pairs 30/60/90 degrees apart come out right, how
// often a wrong one is flagged, and whole reconstructions of 12 views 30 degrees apart and 4
// views 90 degrees apart (and a pepper's 12 from 1.3 m, looked down on; the grasses' 24 in two
// rings) — with the views the report calls registered that are in fact off.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "eval/pose_error.hpp"
#include "eval/reconstruction_evaluation.hpp"
#include "fuse/reconstruction.hpp"
#include "fuse/view_preparation.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"

namespace plantrec::bench {
namespace {

// "Right": within the pair target.
constexpr double kRightDeg = 1.0, kRightMm = 5.0;

struct CaptureCase {
  const char* species;
  Surroundings scene;
  const char* scene_name;
  int views;  // one ring
  // The ring 1.3 m high, 0.8 m out, aimed at 0.25 m: a small plant looked down on, as people
  // stand over a bench. Its flat leaves seen from above leave the turn about the stem free.
  bool from_above = false;
  // Two rings of `views` each, 0.6 and 1.2 m high (the second sees the canopy from above).
  bool two_rings = false;
};
std::string caseName(const CaptureCase& c) {
  return std::string(c.species) + ", " + c.scene_name + ", " +
         (c.two_rings ? std::to_string(2 * c.views) + " views in two rings" : std::to_string(c.views) + " views") +
         (c.from_above ? " from 1.3 m" : "");
}

ScanSimulationOptions captureOptions(const CaptureCase& c, uint64_t seed) {
  ScanSimulationOptions so;
  so.sensor.setAmbientPreset("daylight");
  so.surroundings = c.scene;
  so.seed = seed;
  OrbitPlan p;
  p.views_per_ring = c.views;
  const bool small = std::string(c.species) == "pepper";  // 30 cm over its pot: closer, aimed lower
  p.ring_heights = c.two_rings ? std::vector<double>{0.6, 1.2} : std::vector<double>{c.from_above ? 1.3 : 0.85};
  p.radius = c.from_above ? 0.8 : small ? 1.1 : 1.3;
  p.look_at = Eigen::Vector3d(0, 0, c.from_above ? 0.25 : small ? 0.3 : 0.45);
  so.orbit = p;
  return so;
}

struct PairTally {
  int pairs = 0, right_accepted = 0, wrong = 0, wrong_flagged = 0, right_flagged = 0;
};

// One pair's result and the figures of its true pose: alike, the score could not tell them apart;
// the truth's better, the search missed it.
void listPair(const Scan& scan, int source, int target, const RegistrationResult& r, const PoseError& e,
              const RegistrationResult& at_truth) {
  auto figures = [](const RegistrationResult& x) {
    char b[160];
    std::snprintf(b, sizeof b, "inliers %.3f, overlap %.3f, normals %.2f, free space %.3f, turn %.2f", x.inlier_ratio, x.overlap,
                  x.normal_agreement, x.free_space_violation, x.turn_sharpness.value_or(-1));
    return std::string(b);
  };
  std::fprintf(stderr, "%s %d -> %d: %.2f deg, %.1f mm off, %s%s%s (from %s; %s) | at the truth: %s (%s)\n", scan.root.filename().c_str(),
               source, target, e.rotation_deg, e.translation_mm, verdictName(r.verdict), r.reason.empty() ? "" : ": ", r.reason.c_str(),
               r.hypothesis ? hypothesisSourceName(*r.hypothesis) : "-", figures(r).c_str(), verdictName(at_truth.verdict),
               figures(at_truth).c_str());
}

ReconstructionOptions reconstructionOptions(const BenchOptions& opt) {
  ReconstructionOptions o;
  if (opt.no_plant_axis_sweep) o.registration.gnc.plant_sweep_step_deg = 0;
  if (opt.no_wide_loop_closures) o.loop_closures.min_per_view = 0;
  if (opt.no_corroboration_check) o.check_corroboration = false;
  return o;
}

// Every pair i -> i - step of a ring, registered as the reconstruction registers neighbours (on
// the views' registration clouds; the reconstruction's fallback to the plant alone, for a plant
// that moved against its surroundings, never applies to these orbits and is not repeated here).
void tallyPairs(const Scan& scan, int step, PairTally& t, const ReconstructionOptions& o, bool list_pairs) {
  Reconstruction scratch;
  const detail::PreparedScan ps = detail::prepareViews(scan, o, scratch);
  const int n = int(ps.views.size());
  for (int i = 0; i < n; ++i) {
    const auto& s = ps.views[size_t(i)];
    const auto& g = ps.views[size_t((i - step + n) % n)];
    const RegistrationInputs in = detail::pairInputs(scan, s, g);
    const RegistrationResult r = registerPair(detail::registrationCloud(s), detail::registrationCloud(g), o.registration, in);
    const Eigen::Isometry3d truth =
        scan.frames[size_t((i - step + n) % n)].T_world_cam_truth->inverse() * *scan.frames[size_t(i)].T_world_cam_truth;
    const PoseError e = poseError(r.T_target_source, truth);
    const bool right = e.rotation_deg <= kRightDeg && e.translation_mm <= kRightMm;
    const bool accepted = usableVerdict(r);
    if (list_pairs && (!right || !accepted))
      listPair(scan, i, (i - step + n) % n, r, e,
               assessPose(detail::registrationCloud(s), detail::registrationCloud(g), truth, o.registration, in));
    ++t.pairs;
    t.right_accepted += right && accepted;
    t.right_flagged += right && !accepted;
    t.wrong += !right;
    t.wrong_flagged += !right && !accepted;
  }
}

void printReconstruction(const CaptureCase& c, uint64_t seed, const GeneratedPlant& plant, const Scan& scan,
                         const ReconstructionOptions& o) {
  Reconstruction rec;
  const double seconds = timeOnce([&] { rec = reconstructScan(scan, o); });
  std::vector<Eigen::Isometry3d> truth;
  for (const auto& f : scan.frames) truth.push_back(*f.T_world_cam_truth);
  const auto ev = evaluateReconstruction(rec.T_world_cam, truth, rec.registered, nullptr, &rec.cloud, plant.model.mesh);
  const Reconstruction ceil = fuseWithPoses(scan, truth, o);
  const auto cev = evaluateReconstruction(truth, truth, {}, nullptr, &ceil.cloud, plant.model.mesh);
  const int registered = int(std::count(rec.registered.begin(), rec.registered.end(), true));
  int off = 0;  // per_view holds the registered views only
  for (const PoseError& p : ev.trajectory.per_view) off += p.rotation_deg > kRightDeg || p.translation_mm > kRightMm;
  const bool measured = registered >= 2;
  char worst[64] = "-", on_plant[32] = "-";
  if (measured) {
    std::snprintf(worst, sizeof worst, "%.2f deg, %.1f mm", ev.trajectory.max_rotation_deg, ev.trajectory.max_translation_mm);
    std::snprintf(on_plant, sizeof on_plant, "%.1f mm", ev.maxSurfaceDisplacementMm());
  }
  std::string label = caseName(c);
  label.insert(label.find(','), " " + std::to_string(seed));
  if (scan.range_offset != 0) {
    char offset[48];
    std::snprintf(offset, sizeof offset, " (range offset %+.1f mm)", 1000 * scan.range_offset);
    label += offset;
  }
  std::printf("| %s | %d/%zu | %s | %s | %s | %.3f (%.3f) | %.1f s |\n", label.c_str(), registered, scan.frames.size(),
              measured ? std::to_string(off).c_str() : "-", worst, on_plant, ev.cloud->scores[0].f, cev.cloud->scores[0].f, seconds);
}

}  // namespace

// The camera reads the board intensityBias(A) too far, A its amplitude there: the offset of the
// plant's own face-on leaves (oblique and dark parts read farther still). Two rings: the board
// where the first ring sees the plant (one camera, one calibration).
double cardRangeOffset(const char* species, const ScanSimulationOptions& so) {
  const OrbitPlan& p = *so.orbit;
  const double d = std::hypot(p.radius, p.ring_heights.front() - p.look_at.z());
  const TofSensorModel& m = so.sensor;
  return -m.intensityBias(m.amplitude_gain * plantSpecies(species).leaf_ir / (d * d));
}

void benchCapture(const BenchOptions& opt) {
  std::vector<CaptureCase> cases;
  for (const char* species : {"sugarcane", "maize", "pepper"})
    for (auto [scene, name] : {std::pair{Surroundings::Greenhouse, "greenhouse"}, std::pair{Surroundings::Clutter, "clutter"}})
      for (int views : {12, 4}) cases.push_back({species, scene, name, views});
  cases.push_back({"pepper", Surroundings::Greenhouse, "greenhouse", 12, true});
  for (const char* species : {"sugarcane", "maize"}) cases.push_back({species, Surroundings::Greenhouse, "greenhouse", 12, false, true});
  if (opt.quick) cases.resize(2);
  cases.erase(std::remove_if(cases.begin(), cases.end(), [&](const CaptureCase& c) { return caseName(c).find(opt.filter) == std::string::npos; }),
              cases.end());
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "plantrec-bench-capture";
  std::printf("\n## Real-looking captures: daylight preset, one ring 0.85 m high (and a pepper's from 1.3 m, the grasses' two rings"
              " 0.6 and 1.2 m high), %d plant(s) per species%s%s%s%s"
              " (%d threads)\n\n", opt.plants,
              opt.calibrated_range_offset ? ", read with the range offset a leaf-grey board at the plant's distance calibrates" : "",
              opt.no_plant_axis_sweep ? ", without the plant axis sweep" : "",
              opt.no_wide_loop_closures ? ", without wide loop closures" : "",
              opt.no_corroboration_check ? ", without the corroboration check" : "", threads());
  std::printf("| scan | views registered | registered views off > 1 deg / 5 mm | worst registered view | worst view on the plant (RMS) | F@5mm cloud (ceiling) | time |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  PairTally tally[3];
  const ReconstructionOptions o = reconstructionOptions(opt);
  for (const CaptureCase& c : cases)
    for (uint64_t seed = opt.seed; seed < opt.seed + uint64_t(opt.plants); ++seed) {
      const GeneratedPlant plant = generatePlant(plantSpecies(c.species), seed);
      const std::filesystem::path dir = root / (std::string(c.species) + std::to_string(seed) + "-" + c.scene_name + "-" +
                                                std::to_string(c.views) + (c.from_above ? "-above" : "") +
                                                (c.two_rings ? "-two-rings" : ""));
      std::filesystem::remove_all(dir);
      const ScanSimulationOptions so = captureOptions(c, seed);
      Scan scan = simulateScan(plant.model, &plant.traits, so, dir);
      if (opt.calibrated_range_offset) scan.range_offset = cardRangeOffset(c.species, so);
      printReconstruction(c, seed, plant, scan, o);
      if (c.views == 12 && !c.from_above && !c.two_rings)  // the pair table's rings are the 0.85 m ones
        for (int k = 0; k < 3; ++k) tallyPairs(scan, k + 1, tally[k], o, opt.list_pairs);
      std::filesystem::remove_all(dir);
    }
  std::printf("\n| pairs (from the 12-view rings above) | pairs | right (<= 1 deg / 5 mm) and accepted | wrong | of them flagged | right but flagged |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int k = 0; k < 3; ++k) {
    const PairTally& t = tally[k];
    if (t.pairs == 0) continue;
    std::printf("| %d deg apart | %d | %.0f %% | %d | %s | %d |\n", 30 * (k + 1), t.pairs, 100.0 * t.right_accepted / t.pairs, t.wrong,
                t.wrong ? (std::to_string(int(100.0 * t.wrong_flagged / t.wrong + 0.5)) + " %").c_str() : "-", t.right_flagged);
  }
  std::printf("targets: pairs 15-45 deg >= 99 %% right, 60-90 deg >= 90 %%, >= 99 %% of the wrong ones flagged; no registered view off "
              "by more than 1 deg / 5 mm\n");
}

}  // namespace plantrec::bench
