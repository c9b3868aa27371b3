// The default method in stages: the pair on its grids; the initial guess tried first; else
// hypotheses from every source (pose_hypotheses.hpp), one ranking (hypothesis_ranking.hpp),
// coarse refinement of the best few; the winner refined on the fine grid and assessed. Every
// tuning number is a GncIcpSettings field.
#include <algorithm>

#include "capture/preprocess.hpp"
#include "capture/stage_clock.hpp"
#include "register/hypothesis_ranking.hpp"
#include "register/point_to_plane_icp.hpp"
#include "register/pose_hypotheses.hpp"
#include "register/registration_methods.hpp"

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

IcpScale scaleOf(const IcpScaleSettings& s, double unit) {
  const double grid = s.grid_factor * unit;
  return IcpScale{grid, s.radius_in_grids * grid, s.max_iterations};
}

bool coincide(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double deg, double m) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return Eigen::AngleAxisd(d.linear()).angle() < deg * M_PI / 180 && d.translation().norm() < m;
}

// One registration's state, shared by its stages.
struct GncIcpRun {
  const PointCloud &source, &target;
  const RegistrationOptions& o;
  const RegistrationInputs& in;
  RegistrationResult& r;
  StageClock& clock;
  PointCloud src, tgt;            // on the 1-voxel grid
  PointCloud src_fine, tgt_fine;  // on the fine grid, made when first needed
  std::optional<FreeSpaceTest> free_space;  // the target camera's, built once for every score and assessment

  const TargetView* view() const { return in.target_view ? &*in.target_view : nullptr; }
  const FreeSpaceTest* freeSpace() const { return free_space ? &*free_space : nullptr; }
};

void prepareGrids(GncIcpRun& run) {
  const double v = run.o.voxel;
  bothClouds([&] { run.src = onGrid(run.source, v, run.o.gnc); }, [&] { run.tgt = onGrid(run.target, v, run.o.gnc); });
  if (run.in.target_view && !run.in.target_view->depth.empty())
    run.free_space.emplace(*run.in.target_view, run.o.quality.free_space_margin);
  run.clock.lap("downsample + normals");
}

// A turntable moves the plant by a turn about its axis: the best turn near the free fit replaces
// it when its robust cost is within GncIcpSettings::turn_cost_factor of the free one's.
Eigen::Isometry3d preferTurn(GncIcpRun& run, const TurntableAxis& ax, const Eigen::Isometry3d& free_fit,
                             const IcpScale& scale) {
  const Eigen::AngleAxisd aa(free_fit.linear());
  const double theta0 = aa.angle() * (aa.axis().dot(ax.direction) >= 0 ? 1 : -1);
  const IcpOutcome turn = pointToPlaneAboutAxis(run.src_fine, run.tgt_fine, ax.point, ax.direction, theta0, scale);
  run.r.iterations += turn.iterations;
  const double turn_cost = pointToPlaneCost(run.src_fine, run.tgt_fine, turn.T_target_source, scale);
  const double free_cost = pointToPlaneCost(run.src_fine, run.tgt_fine, free_fit, scale);
  return turn_cost <= run.o.gnc.turn_cost_factor * free_cost ? turn.T_target_source : free_fit;
}

// The last stage: robust point-to-plane ICP on the fine grid from `from`, then the figures.
void refineOnFineGrid(GncIcpRun& run, const Eigen::Isometry3d& from, HypothesisSource source) {
  const double f = run.o.fine_voxel;
  if (run.src_fine.empty())
    bothClouds([&] { run.src_fine = onGrid(run.source, f, run.o.gnc); },
               [&] { run.tgt_fine = onGrid(run.target, f, run.o.gnc); });
  const IcpScale scale = scaleOf(run.o.gnc.fine_scale, f);
  const IcpOutcome fine = pointToPlaneScale(run.src_fine, run.tgt_fine, from, scale);
  run.r.iterations += fine.iterations;
  run.r.T_target_source = fine.T_target_source;
  run.r.hypothesis = source;
  if (run.in.turntable_axis) run.r.T_target_source = preferTurn(run, *run.in.turntable_axis, fine.T_target_source, scale);
  run.clock.lap("refinement");
  assessAlignment(run.src_fine, run.tgt_fine, run.o.quality, run.r, run.view(), run.freeSpace());
  run.clock.lap("assessment");
}

// The initial guess first: when ICP from it fits well, the global search is not needed — nor
// when a verdict (the trial's on the 1-voxel grid, or the fine one) is lowered only by noise: the
// search would converge into the same basin. Measured (bench speed, daylight greenhouse 2x12):
// 23 of 60 trials were refused for "surface orientations partly disagree" alone (inliers
// 0.83-0.94) and searched, at 4.5 s of thread time, to end at the guess in most of them.
// Returns whether the guess was taken; if not, `run.r` is as before but for its times.
bool takeInitialGuess(GncIcpRun& run, const Eigen::Isometry3d& guess) {
  const GncIcpSettings& s = run.o.gnc;
  const IcpOutcome c = pointToPlaneScale(run.src, run.tgt, guess, scaleOf(s.guess_scale, run.o.voxel));
  RegistrationResult trial;
  trial.T_target_source = c.T_target_source;
  QualityOptions q = run.o.quality;
  q.inlier_distance = s.guess_inlier_in_voxels * run.o.voxel;
  assessAlignment(run.src, run.tgt, q, trial, run.view(), run.freeSpace());
  run.clock.lap("initial guess");
  if (!usableVerdict(trial) || !(trial.inlier_ratio > s.guess_min_inlier_ratio)) return false;
  run.r.iterations = c.iterations;
  refineOnFineGrid(run, c.T_target_source, HypothesisSource::InitialGuess);
  if (usableVerdict(run.r)) return true;
  const std::vector<StageTime> times = run.r.times;  // not good enough after all
  run.r = RegistrationResult{};
  run.r.times = times;
  return false;
}

// Every source's hypotheses, in a fixed order (ties in the ranking keep it).
std::vector<PoseHypothesis> proposeHypotheses(GncIcpRun& run, const OverlapScore& score, const PointCloud& coarse_src) {
  const double v = run.o.voxel;
  const GncIcpSettings& s = run.o.gnc;
  auto append = [](std::vector<PoseHypothesis>& to, const std::vector<PoseHypothesis>& from) {
    to.insert(to.end(), from.begin(), from.end());
  };
  const std::vector<PointPair> matches = featureMatches(run.src, run.tgt, v, s);
  std::vector<PoseHypothesis> h = robustFeatureHypotheses(matches, v, run.o.seed, s);
  run.clock.lap("features + gnc");
  if (run.in.initial_guess) h.push_back({*run.in.initial_guess, HypothesisSource::InitialGuess});
  // With both ups known (or assumed: upright cameras, the image's up), the 4-DOF RANSAC.
  const Eigen::Vector3d image_up(0, -1, 0);
  append(h, gravityHypotheses(matches, run.in.source_up.value_or(image_up).normalized(),
                              run.in.target_up.value_or(image_up).normalized(), v, run.o.seed, s));
  h.push_back({Eigen::Isometry3d::Identity(), HypothesisSource::Identity});  // no motion: frames of a sequence
  run.clock.lap("gravity-aligned ransac");
  auto on_coarse = [&](const Eigen::Isometry3d& T) { return score(coarse_src, T); };
  const RegistrationInputs& in = run.in;
  if (in.turntable_axis) {
    const TurntableAxis& ax = *in.turntable_axis;
    append(h, axisSweepHypotheses([&](double a) { return ax.turn(a); }, on_coarse, s.sweep_step_deg, s, HypothesisSource::AxisSweep));
    run.clock.lap("turntable sweep");
  } else if (s.plant_sweep_step_deg > 0 && in.source_up && in.target_up && in.source_axis_point && in.target_axis_point) {
    const TurnFamily turns = plantAxisTurns(*in.source_up, *in.source_axis_point, *in.target_up, *in.target_axis_point);
    append(h, axisSweepHypotheses(turns, on_coarse, s.plant_sweep_step_deg, s, HypothesisSource::PlantAxisSweep));
    run.clock.lap("plant axis sweep");
  }
  return h;
}

// The best hypotheses in rank order through ICP on the coarse grid (wide reach), then the
// 1-voxel grid; returns the one that scores best after both.
PoseHypothesis refineBest(GncIcpRun& run, const std::vector<PoseHypothesis>& h, const std::vector<size_t>& order,
                          const OverlapScore& score, const PointCloud& coarse_src, const PointCloud& coarse_tgt) {
  const GncIcpSettings& s = run.o.gnc;
  const IcpScale wide = scaleOf(s.wide_scale, run.o.voxel), coarse = scaleOf(s.coarse_scale, run.o.voxel);
  // Every refined hypothesis fits onto the same two targets: their maps are built once.
  const IcpTarget wide_target(coarse_tgt, wide, coarse_src.size(), s.max_refined);
  const IcpTarget coarse_target(run.tgt, coarse, run.src.size(), s.max_refined);
  PoseHypothesis best = h[order[0]];
  double best_score = -1;
  std::vector<Eigen::Isometry3d> tried, converged;
  for (size_t k = 0; k < order.size() && tried.size() < s.max_refined; ++k) {
    const PoseHypothesis& cand = h[order[k]];
    auto same_start = [&](const auto& t) { return coincide(t, cand.T_target_source, s.same_hypothesis_deg, s.same_hypothesis_m); };
    if (std::any_of(tried.begin(), tried.end(), same_start)) continue;
    tried.push_back(cand.T_target_source);
    const IcpOutcome w = pointToPlaneScale(coarse_src, wide_target, cand.T_target_source, wide);
    run.r.iterations += w.iterations;
    auto same_end = [&](const auto& t) { return coincide(t, w.T_target_source, s.same_optimum_deg, s.same_optimum_m); };
    if (std::any_of(converged.begin(), converged.end(), same_end)) continue;
    converged.push_back(w.T_target_source);
    if (best_score > 0 && score(run.src, w.T_target_source) < s.min_score_share * best_score) continue;
    const IcpOutcome c = pointToPlaneScale(run.src, coarse_target, w.T_target_source, coarse);
    run.r.iterations += c.iterations;
    const double sc = score(run.src, c.T_target_source);
    if (sc > best_score) best_score = sc, best = {c.T_target_source, cand.source};
  }
  run.clock.lap("coarse icp");
  return best;
}

void searchGlobally(GncIcpRun& run) {
  const double v = run.o.voxel;
  const GncIcpSettings& s = run.o.gnc;
  const OverlapScore score(run.tgt, s.score_radius_in_voxels * v, run.freeSpace());
  const double coarse_grid = s.coarse_grid_in_voxels * v;
  const PointCloud coarse_src = voxelDownsample(run.src, coarse_grid);
  PointCloud coarse_tgt = voxelDownsample(run.tgt, coarse_grid);
  const std::vector<PoseHypothesis> h = proposeHypotheses(run, score, coarse_src);
  const std::vector<size_t> order = rankHypotheses(h, score, coarse_src, run.src, s.ranked_on_fine_grid);
  estimateNormals(coarse_tgt, s.normal_radius_in_grids * coarse_grid, Eigen::Vector3f::Zero());
  const PoseHypothesis best = refineBest(run, h, order, score, coarse_src, coarse_tgt);
  refineOnFineGrid(run, best.T_target_source, best.source);
}

}  // namespace

RegistrationResult registerGncIcp(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                                  const RegistrationInputs& in) {
  RegistrationResult r;
  StageClock clock(r.times);
  GncIcpRun run{source, target, o, in, r, clock, {}, {}, {}, {}, {}};
  prepareGrids(run);
  if (in.initial_guess && takeInitialGuess(run, *in.initial_guess)) return r;
  searchGlobally(run);
  return r;
}

}  // namespace plantrec
