#include "register/registration.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "capture/preprocess.hpp"
#include "register/registration_methods.hpp"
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

PointCloud onGrid(const PointCloud& cloud, double grid, const GncIcpSettings& s) {
  PointCloud g = voxelDownsample(cloud, grid);
  if (!g.hasNormals()) estimateNormals(g, s.normal_radius_in_grids * grid, Eigen::Vector3f::Zero());
  return g;
}

void assessOnFineGrid(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                      const RegistrationInputs& in, RegistrationResult& r) {
  const double f = o.fine_voxel, radius = o.gnc.normal_radius_in_grids * f;
  PointCloud s = voxelDownsample(source, f), t = voxelDownsample(target, f);
  estimateNormals(s, radius, Eigen::Vector3f::Zero());
  estimateNormals(t, radius, Eigen::Vector3f::Zero());
  assessAlignment(s, t, o.quality, r, in.target_view ? &*in.target_view : nullptr);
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

RegistrationResult registerPair(const PointCloud& source_in, const PointCloud& target_in, const RegistrationOptions& o,
                                const RegistrationInputs& in) {
  checkOptions(o);
  RegistrationResult r;
  r.method = registrationMethodName(o.method);
  const PointCloud source = source_in.finitePoints(), target = target_in.finitePoints();
  if (source.empty() || target.empty()) {
    r.cause = VerdictReason::EmptyCloud;
    r.reason = source.empty() ? "the source cloud is empty" : "the target cloud is empty";
    return r;
  }
  if (in.initial_guess && !in.initial_guess->matrix().allFinite()) {
    r.cause = VerdictReason::NonFiniteGuess;
    r.reason = "the initial guess is not finite";
    return r;
  }
  switch (o.method) {
    case RegistrationMethod::Icp: r = registerPlainIcp(source, target, o, in); break;
    case RegistrationMethod::Paper: r = registerPaper(source, target, o, in); break;
    case RegistrationMethod::GncIcp: r = registerGncIcp(source, target, o, in); break;
  }
  r.method = registrationMethodName(o.method);
  if (in.target_up) checkTurnConstraint(source, target, *in.target_up, in.target_axis_point, o.quality, r);
  return r;
}

RegistrationResult assessPose(const PointCloud& source_in, const PointCloud& target_in, const Eigen::Isometry3d& T_target_source,
                              const RegistrationOptions& o, const RegistrationInputs& in) {
  checkOptions(o);
  RegistrationResult r;
  r.method = "given";
  r.T_target_source = T_target_source;
  const PointCloud source = source_in.finitePoints(), target = target_in.finitePoints();
  // On the fine grid as gnc-icp assesses its own results.
  assessAlignment(onGrid(source, o.fine_voxel, o.gnc), onGrid(target, o.fine_voxel, o.gnc), o.quality, r,
                  in.target_view ? &*in.target_view : nullptr);
  if (in.target_up) checkTurnConstraint(source, target, *in.target_up, in.target_axis_point, o.quality, r);
  return r;
}

}  // namespace plantrec
