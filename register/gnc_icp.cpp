// The default method: global alignment from FPFH matches with a robust estimator, the initial
// guess tested beside it, then robust point-to-plane ICP coarse to fine.
#include <algorithm>

#include "capture/preprocess.hpp"
#include "register/fpfh_matching.hpp"
#include "register/point_to_plane_icp.hpp"
#include "register/registration.hpp"
#include "register/robust_pose.hpp"
#include "register/stage_clock.hpp"
#include "register/voxel_hash_map.hpp"

namespace plantrec {
namespace {

// Source and target work side by side (each is serial inside: downsampling).
template <typename F, typename G>
void bothClouds(F&& f, G&& g) {
#pragma omp parallel sections
  {
#pragma omp section
    f();
#pragma omp section
    g();
  }
}

}  // namespace

RegistrationResult detail::registerGncIcp(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o) {
  RegistrationResult r;
  StageClock clock(r.times);
  const double v = o.voxel;
  PointCloud src, tgt;
  bothClouds([&] { src = voxelDownsample(source, v); }, [&] { tgt = voxelDownsample(target, v); });
  // Normals the clouds bring (preprocessing estimates them at full resolution) are averaged per
  // voxel by the downsampling; only clouds without them get new ones. Suite: orbit pairs 90°
  // apart register 100 % with the averaged normals, 80 % with PCA normals on the 1 cm grid.
  if (!src.hasNormals()) estimateNormals(src, 2.5 * v, Eigen::Vector3f::Zero());
  if (!tgt.hasNormals()) estimateNormals(tgt, 2.5 * v, Eigen::Vector3f::Zero());
  clock.lap("downsample + normals");

  // The target camera's free-space test, built once for every score and assessment.
  std::optional<FreeSpaceTest> free_space;
  if (o.target_view && !o.target_view->depth.empty()) free_space.emplace(*o.target_view, o.quality.free_space_margin);
  const TargetView* view = o.target_view ? &*o.target_view : nullptr;
  const FreeSpaceTest* fst = free_space ? &*free_space : nullptr;

  // The fine grid with normals, built once: the last ICP scale and the figures are taken on it.
  PointCloud src_fine, tgt_fine;
  auto finish = [&](const Eigen::Isometry3d& from, int iterations_so_far) {
    if (src_fine.empty()) {  // normals as on the 1-voxel grid: averaged where the clouds bring them
      bothClouds([&] { src_fine = voxelDownsample(source, o.fine_voxel); },
                 [&] { tgt_fine = voxelDownsample(target, o.fine_voxel); });
      if (!source.hasNormals()) estimateNormals(src_fine, 2.5 * o.fine_voxel, Eigen::Vector3f::Zero());
      if (!target.hasNormals()) estimateNormals(tgt_fine, 2.5 * o.fine_voxel, Eigen::Vector3f::Zero());
    }
    const IcpScale fine_scale{o.fine_voxel, 3 * o.fine_voxel, 30};
    const IcpOutcome fine = pointToPlaneScale(src_fine, tgt_fine, from, fine_scale);
    r.iterations = iterations_so_far + fine.iterations;
    r.T_target_source = fine.T_target_source;
    // A turntable moves the plant by a turn about its axis: one degree of freedom where the
    // free fit has six to spend on noise. The turn that fits best replaces the free pose when
    // its robust cost is within 2 % of the free one's; an axis found off (a few pairs of the
    // suite: up to 4 cm) fits worse and the free pose stays. Suite, turntable pairs 45° apart:
    // median 0.122° / 2.74 mm -> 0.075° / 1.40 mm (always the turn: 70-90 % registered; within
    // 0.5 %: 0.117° / 2.74 mm; within 5 %: as 2 %).
    if (o.turntable_axis) {
      const TurntableAxis& ax = *o.turntable_axis;
      const Eigen::AngleAxisd aa(fine.T_target_source.linear());
      const double theta0 = aa.angle() * (aa.axis().dot(ax.direction) >= 0 ? 1 : -1);
      const IcpOutcome turn = pointToPlaneAboutAxis(src_fine, tgt_fine, ax.point, ax.direction, theta0, fine_scale);
      r.iterations += turn.iterations;
      if (pointToPlaneCost(src_fine, tgt_fine, turn.T_target_source, fine_scale) <=
          1.02 * pointToPlaneCost(src_fine, tgt_fine, fine.T_target_source, fine_scale))
        r.T_target_source = turn.T_target_source;
    }
    clock.lap("refinement");
    assessAlignment(src_fine, tgt_fine, o.quality, r, view, fst);
    clock.lap("assessment");
  };

  // A given guess first: when ICP from it fits well, the global search is not needed.
  if (o.initial_guess) {
    const IcpOutcome c = pointToPlaneScale(src, tgt, *o.initial_guess, IcpScale{v, 3 * v, 30});
    RegistrationResult trial;
    trial.T_target_source = c.T_target_source;
    QualityOptions q = o.quality;
    q.inlier_distance = 1.5 * v;
    assessAlignment(src, tgt, q, trial, view, fst);
    clock.lap("initial guess");
    if (trial.verdict == Verdict::Ok && trial.inlier_ratio > 0.8) {
      finish(c.T_target_source, c.iterations);
      // The coarse fit was good; a fine verdict lowered only by noise would come out the same
      // from the global search (it converges into this basin), so that is not run either.
      if (r.verdict == Verdict::Ok || uncertainOnlyThroughNoise(r)) return r;
      const std::vector<StageTime> times = r.times;  // not good enough after all: search globally
      r = RegistrationResult{};
      r.times = times;
    }
  }

  // Global hypothesis from features (Rusu's FPFH at radius 5 voxels, as Open3D's pipeline).
  std::vector<Eigen::Isometry3d> hypotheses;
  std::vector<PointPair> pairs;
  if (src.size() >= 10 && tgt.size() >= 10) {
    const auto fs = fpfhFeatures(src, 5 * v), ft = fpfhFeatures(tgt, 5 * v);
    clock.lap("fpfh");
    const auto matches = matchFeatures(fs, ft, true);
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
  // With both ups known (or assumed: upright cameras), the 4-DOF gravity-aligned RANSAC.
  const Eigen::Vector3d up = o.target_up.value_or(Eigen::Vector3d(0, -1, 0)).normalized();
  const Eigen::Vector3d source_up = o.source_up.value_or(Eigen::Vector3d(0, -1, 0)).normalized();
  for (const auto& h : gravityAlignedRansac(pairs, source_up, up, 2 * v, o.seed)) hypotheses.push_back(h);
  hypotheses.push_back(Eigen::Isometry3d::Identity());  // no motion: frames of a sequence
  const std::vector<Eigen::Isometry3d>& candidates = hypotheses;
  clock.lap("gravity-aligned ransac");

  // Quick score of every candidate: source points within 5 voxels of the target (wide, so that
  // a candidate a few centimetres off still scores), discounted by the share the target camera
  // saw through. The best few go through coarse ICP, first at twice the voxel size.
  const VoxelHashMap near(tgt.points, 5 * v);
  auto scoreOf = [&](const PointCloud& points, const Eigen::Isometry3d& T) {
    const Eigen::Isometry3f Tf = T.cast<float>();
    std::vector<Eigen::Vector3f> moved(points.size());
    size_t inliers = 0;
    for (size_t i = 0; i < points.size(); ++i) moved[i] = Tf * points.points[i], inliers += near.hasNeighbour(moved[i]);
    const double fsv = free_space ? std::max(0.0, free_space->violation(moved)) : 0.0;
    return double(inliers) * (1.0 - fsv) * (1.0 - fsv);
  };
  auto score = [&](const Eigen::Isometry3d& T) { return scoreOf(src, T); };
  // The turntable sweep (360 scores) takes the grid twice as coarse, a third of the points.
  PointCloud src2 = voxelDownsample(src, 2 * v), tgt2 = voxelDownsample(tgt, 2 * v);
  // A turntable: the motion is a turn about its axis. The best turns of a 1° sweep (local maxima
  // at least 10° apart) join the hypotheses: features on thin leaves are often too few for them.
  if (o.turntable_axis) {
    std::vector<double> sweep(360);
    for (int d = 0; d < 360; ++d) sweep[size_t(d)] = scoreOf(src2, o.turntable_axis->turn(d * M_PI / 180));
    std::vector<std::pair<double, int>> peaks;
    for (int d = 0; d < 360; ++d)
      if (sweep[size_t(d)] >= sweep[size_t((d + 359) % 360)] && sweep[size_t(d)] >= sweep[size_t((d + 1) % 360)])
        peaks.emplace_back(-sweep[size_t(d)], d);
    std::sort(peaks.begin(), peaks.end());
    std::vector<int> taken;
    for (const auto& [neg, d] : peaks) {
      if (taken.size() == 3) break;
      if (std::any_of(taken.begin(), taken.end(), [&](int t) { return std::min(std::abs(t - d), 360 - std::abs(t - d)) < 10; }))
        continue;
      taken.push_back(d);
      hypotheses.push_back(o.turntable_axis->turn(d * M_PI / 180));
    }
    clock.lap("turntable sweep");
  }
  // Ranking in two rounds: every hypothesis on the 2-voxel grid, then the best 8 again on the
  // 1-voxel grid, which orders them (ranked on the coarse grid alone, one turntable pair of the
  // suite put a wrong candidate first and failed).
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t i = 0; i < candidates.size(); ++i) ranked.emplace_back(-scoreOf(src2, candidates[i]), i);
  std::stable_sort(ranked.begin(), ranked.end());
  const size_t finals = std::min<size_t>(8, ranked.size());
  for (size_t k = 0; k < finals; ++k) ranked[k].first = -scoreOf(src, candidates[ranked[k].second]);
  std::stable_sort(ranked.begin(), ranked.begin() + long(finals));

  const IcpScale wide{2 * v, 6 * v, 20}, coarse{v, 3 * v, 30};
  estimateNormals(tgt2, 5 * v, Eigen::Vector3f::Zero());
  Eigen::Isometry3d best = candidates[ranked[0].second];
  double best_score = -1;
  // Candidates that coincide (within 2° and 2 cm) with one already refined are skipped: the
  // RANSAC hypotheses come in clusters around the same pose.
  auto coincide = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double deg, double m) {
    const Eigen::Isometry3d d = a.inverse() * b;
    return Eigen::AngleAxisd(d.linear()).angle() < deg * M_PI / 180 && d.translation().norm() < m;
  };
  std::vector<Eigen::Isometry3d> tried, converged;
  for (size_t k = 0; k < ranked.size() && tried.size() < 6; ++k) {
    const Eigen::Isometry3d& cand = candidates[ranked[k].second];
    if (std::any_of(tried.begin(), tried.end(), [&](const auto& t) { return coincide(t, cand, 2.0, 0.02); })) continue;
    tried.push_back(cand);
    const IcpOutcome w = pointToPlaneScale(src2, tgt2, cand, wide);
    r.iterations += w.iterations;
    if (std::any_of(converged.begin(), converged.end(), [&](const auto& t) { return coincide(t, w.T_target_source, 0.5, 0.005); }))
      continue;  // converged to a pose already found
    converged.push_back(w.T_target_source);
    // The coarse scale refines within 3 voxels: it does not double a candidate's score, so one
    // that scores under half the best so far after the wide scale is not refined further.
    if (best_score > 0 && score(w.T_target_source) < 0.5 * best_score) continue;
    const IcpOutcome c = pointToPlaneScale(src, tgt, w.T_target_source, coarse);
    r.iterations += c.iterations;
    const double s = score(c.T_target_source);
    if (s > best_score) best_score = s, best = c.T_target_source;
  }
  clock.lap("coarse icp");

  finish(best, r.iterations);
  return r;
}

}  // namespace plantrec
