// The benchmark harness: repeat a piece of work for a while, report the median.
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace plantrec {
struct ScanSimulationOptions;
}  // namespace plantrec

namespace plantrec::bench {

struct BenchOptions {
  double seconds = 2.0;   // per measurement
  bool quick = false;     // smaller suites (for a smoke run)
  uint64_t seed = 1;
  std::string filter;     // fuse: only the scans whose name contains this; register: the parts
  std::string methods = "icp,paper,gnc-icp";  // register suite: the methods to run
  int plants = 1;           // capture: seeded plants per species (seed, seed + 1, ...)
  bool list_pairs = false;           // capture: every wrong or flagged pair, beside the figures of its true pose
  bool no_plant_axis_sweep = false;  // capture: gnc-icp without it (GncIcpSettings::plant_sweep_step_deg = 0), to compare
  bool no_wide_loop_closures = false;  // capture: loop closures within the near angle only (LoopClosureOptions::min_per_view = 0)
  bool no_corroboration_check = false;  // capture: ReconstructionOptions::check_corroboration = false
  bool calibrated_range_offset = false;  // capture, noise: scans read with the range offset a leaf-grey board calibrates (Scan::range_offset)
};

struct Timing {
  double median = 0, min = 0;  // seconds per call
  int runs = 0;
};

// Calls f at least 3 times and until `seconds` have passed; one warm-up call first.
inline Timing timeRepeated(double seconds, const std::function<void()>& f) {
  using clock = std::chrono::steady_clock;
  f();
  std::vector<double> t;
  const auto start = clock::now();
  while (t.size() < 3 || std::chrono::duration<double>(clock::now() - start).count() < seconds) {
    const auto a = clock::now();
    f();
    t.push_back(std::chrono::duration<double>(clock::now() - a).count());
    if (t.size() > 10000) break;
  }
  std::sort(t.begin(), t.end());
  return {t[t.size() / 2], t.front(), int(t.size())};
}

// Seconds of one call.
inline double timeOnce(const std::function<void()>& f) {
  const auto a = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

inline int threads() { return omp_get_max_threads(); }

// m: the range offset a user calibrates with a board of `species`' leaf IR reflectance face-on
// where the plant of an orbit scan (`so`) stands: the sensor model's intensity bias there, negated
// (bench_capture.cpp).
double cardRangeOffset(const char* species, const ScanSimulationOptions& so);

void benchSimulator(const BenchOptions& opt);
void benchSimulatorRealism(const BenchOptions& opt);
void benchRegistration(const BenchOptions& opt);
void benchFusion(const BenchOptions& opt);
void benchCapture(const BenchOptions& opt);
void benchNoise(const BenchOptions& opt);
void benchTsdf(const BenchOptions& opt);
void benchTraits(const BenchOptions& opt);
void benchSpeed(const BenchOptions& opt);

}  // namespace plantrec::bench
