// What plantrec's exit status says, so that a batch engine (workflow/Snakefile) and scripts
// tell a bad scan from a scan that holds no model and from a fault of plantrec's own.
#pragma once

#include <stdexcept>

#include "capture/input_error.hpp"

namespace plantrec::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternalError = 1,  // a bug, or the machine (disk full, out of memory)
  kExitBadInput = 2,       // a missing or corrupt file, a wrong flag (InputError, CLI11's errors)
  kExitNoResult = 3,       // the input was read, but it holds no model (reconstruct) or alignment (register)
};

// The run finished and wrote what it could (the reconstruction folder with its report), but
// there is no result: no two views registered, or nothing of a plant to fuse.
struct NoResultError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace plantrec::cli
