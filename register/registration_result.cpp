#include "register/registration_result.hpp"

#include <algorithm>

namespace plantrec {

const char* verdictName(Verdict v) {
  switch (v) {
    case Verdict::Ok: return "ok";
    case Verdict::Uncertain: return "uncertain";
    case Verdict::Failed: return "failed";
  }
  return "?";
}

const char* verdictReasonName(VerdictReason r) {
  switch (r) {
    case VerdictReason::None: return "none";
    case VerdictReason::EmptyCloud: return "empty_cloud";
    case VerdictReason::NonFiniteGuess: return "non_finite_guess";
    case VerdictReason::TooFewKeypoints: return "too_few_keypoints";
    case VerdictReason::TooFewPoints: return "too_few_points";
    case VerdictReason::TooFewInliers: return "too_few_inliers";
    case VerdictReason::BarelyOverlap: return "barely_overlap";
    case VerdictReason::FewPointsCoincide: return "few_points_coincide";
    case VerdictReason::NormalsDisagree: return "normals_disagree";
    case VerdictReason::Degenerate: return "degenerate";
    case VerdictReason::SeenThrough: return "seen_through";
    case VerdictReason::LowInlierRatio: return "low_inlier_ratio";
    case VerdictReason::SmallOverlap: return "small_overlap";
    case VerdictReason::NormalsPartlyDisagree: return "normals_partly_disagree";
    case VerdictReason::WeaklyConstrained: return "weakly_constrained";
    case VerdictReason::SomeFreeSpaceViolation: return "some_free_space_violation";
    case VerdictReason::TurnUnconstrained: return "turn_unconstrained";
    case VerdictReason::Uncorroborated: return "uncorroborated";
  }
  return "?";
}

const char* hypothesisSourceName(HypothesisSource s) {
  switch (s) {
    case HypothesisSource::InitialGuess: return "initial_guess";
    case HypothesisSource::FeatureMatches: return "feature_matches";
    case HypothesisSource::GravityRansac: return "gravity_ransac";
    case HypothesisSource::AxisSweep: return "axis_sweep";
    case HypothesisSource::PlantAxisSweep: return "plant_axis_sweep";
    case HypothesisSource::Identity: return "identity";
  }
  return "?";
}

double RegistrationResult::totalSeconds() const {
  double s = 0;
  for (const auto& t : times) s += t.seconds;
  return s;
}

bool RegistrationResult::hasDoubt(VerdictReason d) const { return std::find(doubts.begin(), doubts.end(), d) != doubts.end(); }

}  // namespace plantrec
