// Two views of a scan made ready for one pairwise registration (`plantrec register SCAN --pair
// I J`, the register benchmark): loaded, preprocessed as reconstructScan preprocesses a view,
// with what registerPair needs besides the clouds.
#pragma once

#include <optional>

#include "capture/scan.hpp"
#include "capture/view_preprocessing.hpp"
#include "register/registration.hpp"

namespace plantrec {

// A fixed camera (turntable) sees the room the same in every frame: RemoveStatic drops what
// stays in place, learnt from up to kStaticBackgroundFrames frames of the scan (with only the
// pair, a pixel where one frame sees a leaf and the other the room keeps both).
enum class PairBackground { Keep, RemoveStatic };
constexpr size_t kStaticBackgroundFrames = 12;

struct PreparedPair {
  PointCloud source, target;               // each in its camera's frame, with normals
  RegistrationInputs inputs;               // ups, target's unmasked depth, turntable or plant axis
  std::optional<Eigen::Isometry3d> truth;  // T_target_source from the scan's true poses, if it has them
};

// Throws InputError naming the scan for views that do not exist or are the same.
PreparedPair preparePair(const Scan& scan, int source, int target, const ViewPreprocessingOptions& options,
                         PairBackground background);

}  // namespace plantrec
