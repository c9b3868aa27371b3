// plantrec: one command for simulating, reading, registering, fusing and evaluating plant scans.
#include <omp.h>

#include <iostream>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"plantrec: multi-view 3D reconstruction of plants from Kinect v2 depth scans"};
  app.require_subcommand(1);
  plantrec::cli::setCommandLine(argc, argv);
  app.set_version_flag("--version", std::string("plantrec ") + plantrec::cli::kVersion);
  int threads = 0;
  app.add_option("--threads", threads, "cap the number of threads (0 = all cores)")->check(CLI::Range(0, 1024));
  app.parse_complete_callback([&] {
    if (threads > 0) omp_set_num_threads(threads);
  });
  plantrec::cli::addInfoCommand(app);
  plantrec::cli::addCloudCommand(app);
  plantrec::cli::addPlantCommand(app);
  plantrec::cli::addSimulateCommand(app);
  plantrec::cli::addRegisterCommand(app);
  plantrec::cli::addReconstructCommand(app);
  plantrec::cli::addStatsCommand(app);
  plantrec::cli::addInitScanCommand(app);
  plantrec::cli::addTraitsCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "plantrec: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "plantrec: error: an unknown internal error\n";
    return 1;
  }
  return 0;
}
