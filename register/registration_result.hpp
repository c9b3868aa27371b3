// What a pairwise registration returns: the transform and the figures that let a caller judge
// it (as Open3D's RegistrationResult, plus a verdict and the time per stage).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "capture/stage_clock.hpp"

namespace plantrec {

enum class Verdict { Ok, Uncertain, Failed };
const char* verdictName(Verdict v);

// Why a verdict is not ok: callers decide on this, never on the text (`reason`, for people).
enum class VerdictReason {
  None,                   // ok
  EmptyCloud,             // input
  NonFiniteGuess,
  TooFewKeypoints,        // the paper's method
  TooFewPoints,           // failed
  TooFewInliers,
  BarelyOverlap,
  FewPointsCoincide,
  NormalsDisagree,
  Degenerate,
  SeenThrough,            // free-space violation
  LowInlierRatio,         // uncertain
  SmallOverlap,
  NormalsPartlyDisagree,
  WeaklyConstrained,
  SomeFreeSpaceViolation,
  TurnUnconstrained,      // the turn about the vertical is free (register/turn_constraint.hpp)
  Uncorroborated,         // uncertain, and no loop of views confirms it (fuse/uncorroborated_edges.hpp)
};
// A short stable name (report.json): "low_inlier_ratio", ...
const char* verdictReasonName(VerdictReason r);

// Where the pose a registration returns came from (before refinement): gnc-icp proposes
// hypotheses from several sources and refines the best; the baselines have one each.
enum class HypothesisSource {
  InitialGuess,    // the caller's guess (RegistrationInputs::initial_guess)
  FeatureMatches,  // FPFH matches through a robust estimator (GNC-TLS; the paper: SAC-IA)
  GravityRansac,   // 2-point RANSAC about the known up directions
  AxisSweep,       // a turn about the turntable axis, from a sweep over 360°
  PlantAxisSweep,  // a turn about the plant's vertical axis (views about a plant on the floor), a sweep over 360°
  Identity,        // no motion
};
// A short stable name (report.json): "initial_guess", ...
const char* hypothesisSourceName(HypothesisSource s);

struct RegistrationResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  // maps source points onto the target
  double inlier_ratio = 0;   // share of the source points in the overlap that lie within the inlier distance
  double overlap = 0;        // the larger of the two clouds' shares with points of the other near them
  double inlier_rmse = 0;    // m, over the inliers
  double normal_agreement = 0;  // share of inliers whose normals agree (within 30°)
  // Share of the moved source points that the target camera saw through (its depth there lies
  // well behind them): impossible for a right alignment; -1 when no target depth image was given.
  double free_space_violation = -1;
  // Point-to-plane stability of the inliers (Gelfand et al. 2003, "Geometrically stable sampling
  // for the ICP algorithm"): λ_min / λ_max of Σ J Jᵀ, J = [((p − c)/L) × n; n] about their
  // centroid c, L their RMS distance from it. Near 0: a motion the surfaces do not resist — a
  // round pot turned about its axis, a plane slid along itself. -1 without normals.
  double stability = -1;
  // register/turn_constraint.hpp: the share of inliers a 10° turn about the vertical loses;
  // empty when the up direction is unknown.
  std::optional<double> turn_sharpness;
  size_t inliers = 0;
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // (rotation, translation)
  int iterations = 0;        // refinement iterations, all scales
  Verdict verdict = Verdict::Failed;
  VerdictReason cause = VerdictReason::None;  // why the verdict is not ok (the first reason found)
  std::vector<VerdictReason> doubts;          // every reason an uncertain result has (cause among them)
  std::string reason;        // the same in words, with figures where they help
  std::string method;
  // The source of the hypothesis the returned pose was refined from; empty when none was
  // refined (an empty cloud, a non-finite guess).
  std::optional<HypothesisSource> hypothesis;
  std::vector<StageTime> times;
  double totalSeconds() const;
  bool hasDoubt(VerdictReason d) const;  // among `doubts`
};

}  // namespace plantrec
