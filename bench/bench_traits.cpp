// Plant traits against the truth: for seeded plants of every species, the traits measured on the
// true mesh (the ceiling of the method: what segmentation and measurement make of a perfect
// model) and on end-to-end reconstructions of simulated 2x12 orbit scans — clean, at twice the
// sensor noise, and in a daylight greenhouse — per trait the mean absolute error and R² against
// the generator's traits.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "eval/trait_error.hpp"
#include "fuse/reconstruction.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"
#include "traits/plant_measurement.hpp"

namespace plantrec::bench {
namespace {

struct Sample {
  double measured, truth;
};

// Mean absolute error and R² = 1 − SS_res / SS_tot of paired values.
struct Fit {
  double mae = 0, r2 = 0;
  size_t n = 0;
};
Fit fitOf(const std::vector<Sample>& s) {
  Fit f;
  f.n = s.size();
  if (s.empty()) return f;
  double mean = 0;
  for (const auto& x : s) mean += x.truth / double(s.size());
  double res = 0, tot = 0;
  for (const auto& x : s) {
    f.mae += std::abs(x.measured - x.truth) / double(s.size());
    res += (x.measured - x.truth) * (x.measured - x.truth);
    tot += (x.truth - mean) * (x.truth - mean);
  }
  f.r2 = tot > 0 ? 1 - res / tot : 0;
  return f;
}

// One column of the table: a source of models (truth mesh, clean, 2x noise).
struct Column {
  std::vector<Sample> height, stem_diameter, leaf_length_rel, leaf_area_total, leaf_area_rel, leaf_width_rel, projected_area_rel;
  int plants = 0, count_exact = 0, failures = 0;
  double leaves_matched = 0, leaves_true = 0;
  void add(const PlantMeasurement& m, const PlantTraits& t) {
    const TraitError e = compareTraits(m, t);
    ++plants;
    height.push_back({m.height_m, t.height});
    if (e.stem_diameter_error) stem_diameter.push_back({*m.stem_diameter_m, *m.stem_diameter_m - *e.stem_diameter_error});
    count_exact += e.leaf_count == e.true_leaf_count;
    leaf_area_total.push_back({m.leaf_area_m2, t.totalLeafArea()});
    leaf_area_rel.push_back({m.leaf_area_m2 / t.totalLeafArea() - 1, 0});
    if (e.projected_area_error) projected_area_rel.push_back({*e.projected_area_error / t.projected_area, 0});
    leaves_true += double(t.leaves.size());
    leaves_matched += double(e.leaves.size());
    for (const auto& l : e.leaves) {
      const LeafTraits& r = t.leaves[size_t(l.truth)];
      leaf_length_rel.push_back({l.length_error / r.length, 0});
      leaf_width_rel.push_back({l.width_error / r.width, 0});
    }
  }
};

std::string cell(const Fit& f, double scale, const char* unit, bool r2) {
  if (f.n == 0) return "-";
  char b[64];
  if (r2) std::snprintf(b, sizeof b, "%.1f %s (R² %.2f)", f.mae * scale, unit, f.r2);
  else std::snprintf(b, sizeof b, "%.1f %s", f.mae * scale, unit);
  return b;
}

enum class Capture { Clean, TwiceTheNoise, DaylightGreenhouse };

// The model reconstructed from a simulated 2x12 orbit, as `plantrec reconstruct` measures it.
PointCloud reconstructedModel(const GeneratedPlant& plant, Capture capture, uint64_t seed, const std::filesystem::path& dir) {
  ScanSimulationOptions so;
  if (capture == Capture::TwiceTheNoise) so.sensor.noise_scale = 2.0;
  if (capture == Capture::DaylightGreenhouse) so.sensor.setAmbientPreset("daylight"), so.surroundings = Surroundings::Greenhouse;
  so.seed = seed;
  // The 30 cm pepper alone on a bare floor does not register (its smooth leaves and round pot fit
  // as well turned as not; README, "Scanning a plant"): indoors it stands among boxes, as a
  // phenotyping bench has pots beside it. The open daylight greenhouse has nothing near it.
  if (plant.traits.species == "pepper" && capture != Capture::DaylightGreenhouse) so.surroundings = Surroundings::Clutter;
  OrbitPlan p;  // as the demo: two rings of 12 views, 1.4 m out; closer and lower for the 30 cm pepper
  p.views_per_ring = 12;
  const bool small = plant.traits.species == "pepper";
  p.ring_heights = small ? std::vector<double>{0.5, 0.9} : std::vector<double>{0.6, 1.2};
  p.radius = small ? 1.0 : 1.4;
  p.look_at = Eigen::Vector3d(0, 0, small ? 0.2 : 0.45);
  so.orbit = p;
  std::filesystem::remove_all(dir);
  const Scan scan = simulateScan(plant.model, &plant.traits, so, dir);
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{});
  std::filesystem::remove_all(dir);
  if (rec.frame.up == UpSource::None) throw std::runtime_error("no plant frame (no floor found)");
  return measurementPoints(rec.mesh, rec.cloud);
}

}  // namespace

void benchTraits(const BenchOptions& opt) {
  const int seeds = opt.quick ? 2 : 10;
  const std::vector<std::string> species = {"sugarcane", "maize", "sorghum", "pepper"};
  const char* names[4] = {"true mesh (ceiling)", "reconstruction", "2x noise", "daylight greenhouse"};
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "plantrec-bench-traits";
  std::printf("\n## Traits against the truth: %d plants per species (%d threads)\n", seeds, threads());
  for (const auto& sp : species) {
    if (!opt.filter.empty() && sp.find(opt.filter) == std::string::npos) continue;
    Column col[4];
    double seconds = 0;
    for (int s = 1; s <= seeds; ++s) {
      const GeneratedPlant plant = generatePlant(plantSpecies(sp), uint64_t(s));
      for (int c = 0; c < 4; ++c) {
        try {
          const PointCloud cloud = c == 0 ? surfaceSamples(plant.model.mesh) : reconstructedModel(plant, Capture(c - 1), uint64_t(s), root / sp);
          seconds += timeOnce([&] { col[c].add(measurePlant(cloud), plant.traits); });
        } catch (const std::exception& e) {
          ++col[c].failures;
          std::fprintf(stderr, "%s seed %d, %s: %s\n", sp.c_str(), s, names[c], e.what());
        }
      }
    }
    std::printf("\n### %s (measuring: %.2f s per model)\n\n| trait | target |", sp.c_str(), seconds / (4.0 * seeds));
    for (const char* n : names) std::printf(" %s |", n);
    std::printf("\n|---|---|---|---|---|---|\n");
    auto row = [&](const char* trait, const char* target, auto&& f) {
      std::printf("| %s | %s |", trait, target);
      for (const Column& c : col) std::printf(" %s |", f(c).c_str());
      std::printf("\n");
    };
    row("height", "1 cm, R² 0.98", [](const Column& c) { return cell(fitOf(c.height), 100, "cm", true); });
    row("stem diameter (5 cm up)", "2 mm", [](const Column& c) { return cell(fitOf(c.stem_diameter), 1000, "mm", false); });
    row("leaf count exact", "90 %", [](const Column& c) {
      return c.plants ? std::to_string(int(100.0 * c.count_exact / c.plants + 0.5)) + " % of " + std::to_string(c.plants) : std::string("-");
    });
    row("leaves matched to true ones", "-", [](const Column& c) {
      return c.leaves_true > 0 ? std::to_string(int(100.0 * c.leaves_matched / c.leaves_true + 0.5)) + " %" : std::string("-");
    });
    row("leaf length (matched)", "5 %", [](const Column& c) { return cell(fitOf(c.leaf_length_rel), 100, "%", false); });
    row("leaf width (matched)", "-", [](const Column& c) { return cell(fitOf(c.leaf_width_rel), 100, "%", false); });
    row("leaf area, total", "10 %, R² 0.98", [](const Column& c) {
      const Fit r = fitOf(c.leaf_area_total);
      return c.plants ? cell(fitOf(c.leaf_area_rel), 100, "%", false) + " (R² " + std::to_string(r.r2).substr(0, 4) + ")" : std::string("-");
    });
    row("projected area (top view)", "5 %", [](const Column& c) { return cell(fitOf(c.projected_area_rel), 100, "%", false); });
    row("failed", "0", [](const Column& c) { return std::to_string(c.failures); });
  }
}

}  // namespace plantrec::bench
