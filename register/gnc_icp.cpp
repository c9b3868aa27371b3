// The default method: global alignment from FPFH matches with a robust estimator, the initial
// guess tested beside it, then robust point-to-plane ICP coarse to fine.
#include <algorithm>

#include "capture/preprocess.hpp"
#include "register/fpfh_matching.hpp"
#include "register/point_to_plane_icp.hpp"
#include "register/registration.hpp"
#include "register/robust_pose.hpp"
#include "register/stage_clock.hpp"

namespace plantrec {

RegistrationResult detail::registerGncIcp(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o) {
  RegistrationResult r;
  StageClock clock(r.times);
  const double v = o.voxel;
  PointCloud src = voxelDownsample(source, v), tgt = voxelDownsample(target, v);
  estimateNormals(src, 2.5 * v, Eigen::Vector3f::Zero());
  estimateNormals(tgt, 2.5 * v, Eigen::Vector3f::Zero());
  clock.lap("downsample + normals");

  // Global hypothesis from features (Rusu's FPFH at radius 5 voxels, as Open3D's pipeline).
  std::vector<Eigen::Isometry3d> hypotheses;
  if (src.size() >= 10 && tgt.size() >= 10) {
    const auto fs = computeFpfh(src, src, 5 * v), ft = computeFpfh(tgt, tgt, 5 * v);
    clock.lap("fpfh");
    const auto matches = matchFeatures(fs, ft, true);
    std::vector<PointPair> pairs;
    for (const auto& [i, j] : matches)
      pairs.push_back({src.points[size_t(i)].cast<double>(), tgt.points[size_t(j)].cast<double>()});
    const std::vector<int> kept = tupleTest(pairs, o.seed);
    std::vector<PointPair> consistent;
    for (int k : kept) consistent.push_back(pairs[size_t(k)]);
    const RobustPose pose = gncTruncatedLeastSquares(consistent, 1.5 * v);
    if (pose.inliers >= 3) hypotheses.push_back(pose.T_target_source);
    clock.lap("matching + gnc");
  }
  if (o.initial_guess) hypotheses.push_back(*o.initial_guess);
  if (hypotheses.empty()) hypotheses.push_back(Eigen::Isometry3d::Identity());

  // Each hypothesis through coarse ICP; keep the one whose result fits best.
  const IcpScale coarse{v, 3 * v, 30};
  RegistrationResult best;
  double best_score = -1;
  for (const auto& h : hypotheses) {
    const IcpOutcome c = pointToPlaneScale(src, tgt, h, coarse);
    RegistrationResult trial;
    trial.T_target_source = c.T_target_source;
    QualityOptions q = o.quality;
    q.inlier_distance = 1.5 * v;
    assessAlignment(src, tgt, q, trial, o.target_view ? &*o.target_view : nullptr);
    // Inliers that agree in orientation, discounted by what the target camera saw through.
    const double score = double(trial.inliers) * trial.normal_agreement * (1.0 - std::max(0.0, trial.free_space_violation));
    r.iterations += c.iterations;
    if (score > best_score) best_score = score, best = trial;
  }
  clock.lap("hypotheses");

  const IcpOutcome fine = refinePointToPlane(source, target, best.T_target_source, coarseToFine(v / 2, o.fine_voxel));
  r.iterations += fine.iterations;
  r.T_target_source = fine.T_target_source;
  clock.lap("refinement");
  assessOnGrid(source, target, o.fine_voxel, o, r);
  clock.lap("assessment");
  return r;
}

}  // namespace plantrec
