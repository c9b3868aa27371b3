// plantrec: one command for simulating, reading, registering, fusing and evaluating plant scans.
#include <omp.h>

#include <cstdio>
#include <iostream>

#include "capture/allocator_tuning.hpp"
#include "cli/commands.hpp"

namespace {

// --quiet: nothing on stdout (the summaries), no progress on stderr; errors still go to stderr.
void silenceStdout() {
  if (!std::freopen("/dev/null", "w", stdout)) std::cerr << "plantrec: warning: --quiet could not silence stdout\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace plantrec::cli;
  plantrec::keepFreedMemoryForReuse();
  CLI::App app{"plantrec: multi-view 3D reconstruction of plants from Kinect v2 depth scans"};
  app.footer("Exit status: 0 done; 2 bad input (a missing or corrupt file, a wrong flag); 3 no result (the scan holds no "
             "plant model, the pair no alignment: what could be written, was); 1 an internal error.");
  app.require_subcommand(1);
  setCommandLine(argc, argv);
  app.set_version_flag("--version", std::string("plantrec ") + kVersion);
  int threads = 0;
  bool quiet = false;
  app.add_option("--threads", threads, "cap the number of threads (0 = all cores)")->check(CLI::Range(0, 1024));
  app.add_flag("-q,--quiet", quiet, "print only errors (for batch runs; the output files are the same)");
  app.parse_complete_callback([&] {
    if (threads > 0) omp_set_num_threads(threads);
    if (quiet) setQuiet(), silenceStdout();
  });
  addInfoCommand(app);
  addCloudCommand(app);
  addPlantCommand(app);
  addSimulateCommand(app);
  addRegisterCommand(app);
  addReconstructCommand(app);
  addStatsCommand(app);
  addInitScanCommand(app);
  addTraitsCommand(app);
  addReportCommand(app);
  addSummaryCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the message (or the help, code 0)
    return code == 0 ? kExitOk : kExitBadInput;
  } catch (const plantrec::InputError& e) {
    std::cerr << "plantrec: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const NoResultError& e) {
    std::cerr << "plantrec: no result: " << e.what() << "\n";
    return kExitNoResult;
  } catch (const std::exception& e) {
    std::cerr << "plantrec: error: " << e.what() << "\n";
    return kExitInternalError;
  } catch (...) {
    std::cerr << "plantrec: error: an unknown internal error\n";
    return kExitInternalError;
  }
  return kExitOk;
}
