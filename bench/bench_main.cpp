// plantrec_bench: the speed and accuracy targets of DESIGN.md, measured in one run and printed
// as Markdown tables. `plantrec_bench [sim] [register] [fuse] [capture] [noise] [tsdf] [traits] [speed] [--seconds S] [--quick] [--threads N]`.
#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <set>

#include "bench/bench_util.hpp"
#include "capture/allocator_tuning.hpp"

int main(int argc, char** argv) {
  plantrec::keepFreedMemoryForReuse();  // as the plantrec command runs
  CLI::App app{"plantrec benchmarks: simulator throughput, registration accuracy and speed"};
  plantrec::bench::BenchOptions opt;
  std::vector<std::string> sections;
  int threads = 0;
  app.add_option("sections", sections, "which sections to run: sim, register, fuse, capture, noise, tsdf, traits, speed (default: all)");
  app.add_option("--seconds", opt.seconds, "time per measurement")->capture_default_str();
  app.add_flag("--quick", opt.quick, "smaller suites");
  app.add_option("--filter", opt.filter, "fuse, capture: only the scans whose name contains this text (e.g. 'noise', 'pepper, clutter'); register: 'table 2', 'suite' or 'bunny'; speed: 'floor', 'daylight' or 'growth'");
  app.add_option("--methods", opt.methods, "register suite: the methods to run, comma-separated")->capture_default_str();
  app.add_option("--plants", opt.plants, "capture, noise: seeded plants per species (seeds --seed, --seed + 1, ...)")
      ->capture_default_str()->check(CLI::Range(1, 50));
  app.add_flag("--list-pairs", opt.list_pairs,
               "capture: list every wrong or flagged pair with its figures and those of the true pose (on stderr)");
  app.add_flag("--no-plant-axis-sweep", opt.no_plant_axis_sweep, "capture: register without the sweep about the plant's axis (the comparison)");
  app.add_flag("--no-wide-loop-closures", opt.no_wide_loop_closures,
               "capture: loop closures between views that look alike only, no wide or cross-chain pairs (the comparison)");
  app.add_flag("--no-corroboration-check", opt.no_corroboration_check,
               "capture: let an uncertain pair no loop of views runs through place views (the comparison)");
  app.add_flag("--calibrated-range-offset", opt.calibrated_range_offset,
               "capture, noise: read each scan with the range offset a board of leaf reflectance at the plant's distance calibrates");
  app.add_option("--threads", threads, "thread cap (0 = all cores)");
  CLI11_PARSE(app, argc, argv);
  if (threads > 0) omp_set_num_threads(threads);
  const std::set<std::string> want(sections.begin(), sections.end());
  auto run = [&](const std::string& s) { return want.empty() || want.count(s); };
  std::printf("# plantrec benchmark\n");
  try {
    if (run("sim")) plantrec::bench::benchSimulator(opt);
    if (run("register")) plantrec::bench::benchRegistration(opt);
    if (run("fuse")) plantrec::bench::benchFusion(opt);
    if (run("capture")) plantrec::bench::benchCapture(opt);
    if (run("noise")) plantrec::bench::benchNoise(opt);
    if (run("tsdf")) plantrec::bench::benchTsdf(opt);
    if (run("traits")) plantrec::bench::benchTraits(opt);
    if (run("speed")) plantrec::bench::benchSpeed(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plantrec_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
