// An input that cannot be used as it is — a missing or corrupt file, a folder of the wrong
// layout, a scan too small for the work asked: the user's to fix, not a fault of plantrec.
// The command line exits with its own code for it (cli/exit_codes.hpp), so that a batch
// engine tells a bad scan from a bug.
#pragma once

#include <stdexcept>

namespace plantrec {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace plantrec
