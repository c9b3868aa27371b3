#include "register/registration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "capture/preprocess.hpp"
#include "register/turn_constraint.hpp"

namespace plantrec {

RegistrationMethod registrationMethodFromName(const std::string& name) {
  if (name == "icp") return RegistrationMethod::Icp;
  if (name == "paper") return RegistrationMethod::Paper;
  if (name == "gnc-icp") return RegistrationMethod::GncIcp;
  throw std::invalid_argument("unknown registration method '" + name + "' (known: gnc-icp, paper, icp)");
}

const char* registrationMethodName(RegistrationMethod m) {
  switch (m) {
    case RegistrationMethod::Icp: return "icp";
    case RegistrationMethod::Paper: return "paper";
    case RegistrationMethod::GncIcp: return "gnc-icp";
  }
  return "?";
}

void detail::assessOnGrid(const PointCloud& source, const PointCloud& target, double voxel, const RegistrationOptions& o,
                          RegistrationResult& r) {
  PointCloud s = voxelDownsample(source, voxel), t = voxelDownsample(target, voxel);
  estimateNormals(s, 2.5 * voxel, Eigen::Vector3f::Zero());
  estimateNormals(t, 2.5 * voxel, Eigen::Vector3f::Zero());
  assessAlignment(s, t, o.quality, r, o.target_view ? &*o.target_view : nullptr);
}

namespace {
// Grids finer than this or coarser than that are no registration settings but mistakes: thrown
// here, before any parallel region (an exception cannot leave one: it would end the process).
constexpr double kMinGrid = 1e-4, kMaxGrid = 1.0;  // m
void checkOptions(const RegistrationOptions& o) {
  auto grid = [](double v) { return std::isfinite(v) && v >= kMinGrid && v <= kMaxGrid; };
  if (!grid(o.voxel)) throw std::invalid_argument("registration: voxel must be in [1e-4, 1] m, got " + std::to_string(o.voxel));
  if (!grid(o.fine_voxel))
    throw std::invalid_argument("registration: fine_voxel must be in [1e-4, 1] m, got " + std::to_string(o.fine_voxel));
}
}  // namespace

RegistrationResult registerPair(const PointCloud& source_in, const PointCloud& target_in, const RegistrationOptions& o) {
  checkOptions(o);
  RegistrationResult r;
  r.method = registrationMethodName(o.method);
  const PointCloud source = source_in.finitePoints(), target = target_in.finitePoints();
  if (source.empty() || target.empty()) {
    r.cause = VerdictReason::EmptyCloud;
    r.reason = source.empty() ? "the source cloud is empty" : "the target cloud is empty";
    return r;
  }
  if (o.initial_guess && !o.initial_guess->matrix().allFinite()) {
    r.cause = VerdictReason::NonFiniteGuess;
    r.reason = "the initial guess is not finite";
    return r;
  }
  switch (o.method) {
    case RegistrationMethod::Icp: r = detail::registerPlainIcp(source, target, o); break;
    case RegistrationMethod::Paper: r = detail::registerPaper(source, target, o); break;
    case RegistrationMethod::GncIcp: r = detail::registerGncIcp(source, target, o); break;
  }
  r.method = registrationMethodName(o.method);
  if (o.target_up) checkTurnConstraint(source, target, *o.target_up, o.quality, r);
  return r;
}

}  // namespace plantrec
