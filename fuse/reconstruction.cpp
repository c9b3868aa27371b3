#include "fuse/reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "capture/excess_green.hpp"
#include "capture/input_error.hpp"
#include "capture/parallel_for.hpp"
#include "fuse/loop_closures.hpp"
#include "fuse/uncorroborated_edges.hpp"
#include "fuse/view_preparation.hpp"
#include "capture/stage_clock.hpp"

namespace plantrec {

using detail::PreparedScan;
using detail::PreparedView;

namespace {
// The groups of views, the one the model is built from first: the largest (a stable sort keeps
// view 0's group ahead of an equal one). A scan whose first view failed still makes a model of
// the views that agree.
std::vector<std::vector<int>> modelGroupFirst(std::vector<std::vector<int>> groups) {
  std::stable_sort(groups.begin(), groups.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return groups;
}

// The prepared views fused on given poses, every view registered (fuseWithPoses' work). A
// turntable's axis pixels, already restored for the estimate, are restored again about the
// given poses' axis.
CeilingModel fuseCeiling(const Scan& scan, PreparedScan& ps, const std::vector<Eigen::Isometry3d>& T_world_cam,
                         const ReconstructionOptions& o) {
  Reconstruction c;
  StageClock clock(c.times);
  c.T_world_cam = T_world_cam;
  c.registered.assign(T_world_cam.size(), true);
  ReconstructionOptions quiet = o;
  quiet.progress = nullptr;
  if (ps.turntable && o.restore_axis) detail::restoreAxisPixels(scan, ps, c.T_world_cam, c.registered, quiet, c);
  detail::fuseViews(scan, detail::isolatedViews(scan, ps.views, c.T_world_cam, c.registered, quiet), quiet, c, clock);
  return {std::move(c.cloud), std::move(c.mesh)};
}

// The plant and what stood near it did not move together between the two views: at the pose the
// surroundings registered, the plants alone contradict it — their points do not coincide, or
// one camera saw through the other's plant. (Too few points or too little overlap of the plants
// alone say nothing either way; nor do their normals — measured, a pepper's leaves 90° apart
// disagree at the right pose — nor a free-space doubt of the surroundings alone — boxes 90°
// apart raise it at right poses.)
bool surroundingsMoved(const RegistrationResult& plant) {
  const VerdictReason c = plant.cause;
  return plant.verdict == Verdict::Failed &&
         (c == VerdictReason::FewPointsCoincide || c == VerdictReason::SeenThrough);
}

// A pair registered on what registrationCloud gives (the views only read, so pairs may run on
// several threads). Where that was the surroundings, the plants are assessed at the result:
// `surroundings_moved` says the plant moved against what stood near it (a turntable read as an
// orbit, a pot turned by hand).
struct PairOutcome {
  RegistrationResult result;
  bool on_surroundings = false;
  bool surroundings_moved = false;
};

PairOutcome registerOnViews(const PreparedScan& ps, size_t src, size_t tgt, const RegistrationOptions& ro,
                            const RegistrationInputs& in) {
  const PreparedView &s = ps.views[src], &t = ps.views[tgt];
  PairOutcome out;
  out.on_surroundings = !s.surroundings.empty() || !t.surroundings.empty();
  out.result = registerPair(detail::registrationCloud(s), detail::registrationCloud(t), ro, in);
  if (!out.on_surroundings) return out;
  RegistrationResult plant = out.result;  // the plants as preprocessed (on the fine grid, with normals): no second grid
  assessAlignment(s.cloud, t.cloud, ro.quality, plant, in.target_view ? &*in.target_view : nullptr);
  out.surroundings_moved = surroundingsMoved(plant);
  return out;
}

// When the plant moved against its surroundings, every view's surroundings are dropped and the
// pair is registered on the plants alone.
RegistrationResult completeViewPair(PreparedScan& ps, size_t src, size_t tgt, const RegistrationOptions& ro,
                                    const RegistrationInputs& in, PairOutcome outcome, Reconstruction& rec) {
  if (!outcome.surroundings_moved) return std::move(outcome.result);
  for (auto& v : ps.views) v.surroundings = PointCloud{};
  rec.warnings.push_back("views " + std::to_string(src) + " and " + std::to_string(tgt) +
                         ": the plant moved against what stands near it (a turntable?): pairs registered on the plant alone");
  return registerPair(ps.views[src].cloud, ps.views[tgt].cloud, ro, in);
}

// What the pair registrations of one scan share: each pair's options, and where its result goes.
struct ScanRegistration {
  const Scan& scan;
  PreparedScan& ps;
  const ReconstructionOptions& o;
  Reconstruction& rec;

  RegistrationInputs inputs(size_t src, size_t tgt, const std::optional<Eigen::Isometry3d>& guess) const {
    RegistrationInputs in = detail::pairInputs(scan, ps.views[src], ps.views[tgt]);
    in.initial_guess = guess;
    return in;
  }
  // Ok edges, and edges uncertain only through what noise lowers (fewer coinciding points,
  // noisier normals) while the free-space and overlap checks passed, go to the pose graph (which
  // still prunes the wrong ones); the others are kept as rejected. Returns whether it was an edge.
  enum class Pair { Odometry, LoopClosure };
  bool record(size_t src, size_t tgt, const RegistrationResult& r, Pair pair) {
    ReconstructionEdge e;
    e.edge.source = int(src), e.edge.target = int(tgt), e.edge.loop_closure = pair == Pair::LoopClosure;
    e.pairwise = r;
    const bool usable = usableVerdict(r);
    if (!usable) {
      rec.rejected.push_back(e);
      return false;
    }
    e.edge.T_target_source = r.T_target_source;
    e.edge.information = r.information;
    e.edge.note = verdictName(r.verdict);
    rec.edges.push_back(e);
    return true;
  }
};

// Outcomes registered on all threads (registerOnViews only reads the views), then recorded in
// their order as one thread would: after a pair has dropped the surroundings (completeViewPair),
// the later pairs registered on them are registered again, on the plants alone.
// `recorded(k, r, kept)` sees each pair's final result in order, and whether it became an edge.
template <typename Recorded>
void recordInOrder(ScanRegistration& sr, const std::vector<std::pair<size_t, size_t>>& pairs,
                   const std::vector<RegistrationInputs>& inputs, std::vector<PairOutcome>& outcomes,
                   ScanRegistration::Pair kind, const Recorded& recorded) {
  const RegistrationOptions& ro = sr.o.registration;
  bool dropped = false;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto [src, tgt] = pairs[k];
    if (dropped && outcomes[k].on_surroundings) outcomes[k] = registerOnViews(sr.ps, src, tgt, ro, inputs[k]);
    dropped = dropped || outcomes[k].surroundings_moved;
    const RegistrationResult r = completeViewPair(sr.ps, src, tgt, ro, inputs[k], std::move(outcomes[k]), sr.rec);
    recorded(k, r, sr.record(src, tgt, r, kind));
  }
}

// Odometry: each view registered to the one before it, in kOdometryChains interleaved chains
// (steps 1, 3, 5, ... and 2, 4, 6, ...), each step's guess the last usable step of its own chain
// (a ring's steps are alike): the chains run side by side, and the same pairs get the same
// guesses whatever the thread count. Measured (bench speed, sugarcane 2x12, two runs each): odometry
// 1.29 / 1.27 s as one chain (each guess the step before, the threads inside each pair's ICP) ->
// 0.96 / 0.97 s as two on the floor, 1.34 / 1.35 -> 0.99 / 1.01 s in a daylight greenhouse; the
// fuse bench's accuracy as before. A failed step is taken as the previous usable one (or the
// identity).
constexpr size_t kOdometryChains = 2;

template <typename Progress>
OdometryChains runOdometry(ScanRegistration& sr, const Progress& progress) {
  const size_t n = sr.ps.views.size();
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t i = 1; i < n; ++i) pairs.emplace_back(i, i - 1);
  std::vector<RegistrationInputs> inputs(pairs.size());
  std::vector<PairOutcome> outcomes(pairs.size());
  std::mutex progress_lock;
  int registered = 0;
  parallelForEach(
      kOdometryChains,
      [&](size_t chain) {
        std::optional<Eigen::Isometry3d> step;
        for (size_t k = chain; k < pairs.size(); k += kOdometryChains) {
          inputs[k] = sr.inputs(pairs[k].first, pairs[k].second, step);
          outcomes[k] = registerOnViews(sr.ps, pairs[k].first, pairs[k].second, sr.o.registration, inputs[k]);
          if (usableVerdict(outcomes[k].result)) step = outcomes[k].result.T_target_source;
          const std::lock_guard<std::mutex> lock(progress_lock);
          progress("odometry", ++registered, int(pairs.size()));
        }
      },
      [](int, int) {});
  OdometryChains od{std::vector<Eigen::Isometry3d>(n, Eigen::Isometry3d::Identity()), std::vector<size_t>(n, 0)};
  std::optional<Eigen::Isometry3d> step;
  recordInOrder(sr, pairs, inputs, outcomes, ScanRegistration::Pair::Odometry, [&](size_t k, const RegistrationResult& r, bool kept) {
    const size_t i = pairs[k].first;
    if (kept) {
      od.chain[i] = od.chain[i - 1];
      step = r.T_target_source;
    } else {
      od.chain[i] = step ? od.chain[i - 1] : i;
      sr.rec.warnings.push_back("odometry " + std::to_string(i) + " -> " + std::to_string(i - 1) + " " +
                                verdictName(r.verdict) + ": " + r.reason);
    }
    od.T_world_cam[i] = od.T_world_cam[i - 1] * step.value_or(Eigen::Isometry3d::Identity());
  });
  return od;
}

// The loop closure candidates registered on all threads, then recorded in candidate order.
template <typename Progress>
void registerLoopClosures(ScanRegistration& sr, const std::vector<LoopCandidate>& candidates, const Progress& progress) {
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<RegistrationInputs> inputs;
  for (const LoopCandidate& l : candidates) {
    pairs.emplace_back(l.source, l.target);
    inputs.push_back(sr.inputs(l.source, l.target, l.guess));
  }
  std::vector<PairOutcome> outcomes(candidates.size());
  auto registerCandidate = [&](size_t c) {
    outcomes[c] = registerOnViews(sr.ps, pairs[c].first, pairs[c].second, sr.o.registration, inputs[c]);
  };
  parallelForEach(candidates.size(), registerCandidate,
                  [&](int d, int t) { progress("loop candidates", d, t); });  // tried; the summary counts those kept
  recordInOrder(sr, pairs, inputs, outcomes, ScanRegistration::Pair::LoopClosure, [](size_t, const RegistrationResult&, bool) {});
}

// Rounds of the view check: a view left out changes the solution, which is checked again.
constexpr int kViewCheckRounds = 2;

// The pose graph over the edges between views not `left_out` (their floors left out too) that the
// cycle check did not blame; the results per edge of `all`, the others not kept.
PoseGraphResult solveWithout(const std::vector<Eigen::Isometry3d>& T, const std::vector<ReconstructionEdge>& all,
                             const std::vector<bool>& left_out, PoseGraphInputs gi, const PoseGraphOptions& go) {
  std::vector<PoseGraphEdge> edges;
  std::vector<size_t> index;
  for (size_t e = 0; e < all.size(); ++e)
    if (!all[e].cycle_inconsistent && !left_out[size_t(all[e].edge.source)] && !left_out[size_t(all[e].edge.target)])
      edges.push_back(all[e].edge), index.push_back(e);
  for (size_t i = 0; i < gi.floor_planes.size() && i < left_out.size(); ++i)
    if (left_out[i]) gi.floor_planes[i].reset();
  const PoseGraphResult g = optimizePoseGraph(T, edges, gi, go);
  PoseGraphResult out = g;
  out.edge_kept.assign(all.size(), false);
  out.edge_rotation_error_deg.assign(all.size(), 0.0);
  out.edge_translation_error_m.assign(all.size(), 0.0);
  for (size_t k = 0; k < index.size(); ++k) {
    out.edge_kept[index[k]] = g.edge_kept[k];
    out.edge_rotation_error_deg[index[k]] = g.edge_rotation_error_deg[k];
    out.edge_translation_error_m[index[k]] = g.edge_translation_error_m[k];
  }
  return out;
}

// The multiview refinement of the model's views (fuse/multiview_refinement.hpp) on their
// registration clouds; the corrections it did not apply.
int refineViews(const PreparedScan& ps, const Scan& scan, const ReconstructionOptions& o, Reconstruction& rec) {
  MultiviewRefinementOptions mo = o.refinement;
  mo.fix_first = !scan.hasKnownPoses();
  std::vector<const PointCloud*> clouds;  // on what the pairs were registered on (the surroundings pin the turn)
  for (const auto& v : ps.views) clouds.push_back(&detail::registrationCloud(v));
  const MultiviewRefinementResult m = refineViewsAgainstModel(clouds, rec.T_world_cam, rec.registered, mo);
  rec.T_world_cam = m.T_world_cam;
  return m.corrections_rejected;
}

// The graph's solution as the reconstruction's poses, groups and kept edges; the world anchored
// at the model's first view when view 0 is not in it.
void takeSolution(const PoseGraphResult& g, const Scan& scan, Reconstruction& rec) {
  const size_t n = g.T_world_cam.size();
  rec.T_world_cam = g.T_world_cam;
  rec.components = modelGroupFirst(g.components);
  rec.registered.assign(n, false);
  for (int v : rec.components[0]) rec.registered[size_t(v)] = true;
  if (const int anchor = rec.components[0].front(); anchor != 0 && !scan.hasKnownPoses()) {
    const Eigen::Isometry3d A = rec.T_world_cam[size_t(anchor)].inverse();
    for (auto& P : rec.T_world_cam) P = A * P;
  }
  for (size_t e = 0; e < rec.edges.size(); ++e) rec.edges[e].kept = g.edge_kept[e];
  rec.floor_views = 0;
  for (size_t i = 0; i < n; ++i) rec.floor_views += g.floor_kept[i] && rec.registered[i];
}

// The cycle check over the graph's edges: blamed edges marked, and a warning each.
std::vector<PoseGraphEdge> graphEdges(const Reconstruction& rec) {
  std::vector<PoseGraphEdge> edges;
  for (const auto& e : rec.edges) edges.push_back(e.edge);
  return edges;
}

void checkEdgeCycles(const ReconstructionOptions& o, Reconstruction& rec) {
  const std::vector<PoseGraphEdge> edges = graphEdges(rec);
  const CycleCheckResult c = checkCycles(edges, std::vector<bool>(edges.size(), true), o.cycle_check);
  rec.cycle_check.triangles = int(c.triangles.size());
  rec.cycle_check.failed = int(std::count_if(c.triangles.begin(), c.triangles.end(), [](const auto& t) { return t.failed; }));
  rec.cycle_check.max_rotation_deg = c.max_rotation_deg, rec.cycle_check.max_translation_m = c.max_translation_m;
  for (size_t e = 0; e < rec.edges.size(); ++e) {
    ReconstructionEdge& re = rec.edges[e];
    re.cycles = c.cycles[e], re.failed_cycles = c.failed[e], re.cycle_inconsistent = c.inconsistent[e];
    if (re.cycle_inconsistent)
      rec.warnings.push_back("pair " + std::to_string(re.edge.source) + " -> " + std::to_string(re.edge.target) + ": all " +
                             std::to_string(re.cycles) + " triangles of views through it fail to close (a wrong fit that " +
                             "scored well): left out of the pose graph");
  }
}

void addGivenEdges(const ReconstructionInputs& in, Reconstruction& rec) {
  for (const auto& e : in.given_edges) {
    ReconstructionEdge re;
    re.edge = e;
    re.origin = EdgeOrigin::Given;
    rec.edges.push_back(re);
  }
}

// The views placed: the pose graph, the multiview refinement, then each view against its
// overlapping neighbours' depth (fuse/view_consistency.hpp); a view they contradict is left out
// and the graph solved again without its edges.
void placeViews(const std::vector<Eigen::Isometry3d>& T, const PreparedScan& ps, const Scan& scan, const PoseGraphInputs& gi,
                const ReconstructionOptions& o, Reconstruction& rec, StageClock& clock) {
  std::vector<bool> left_out(T.size(), false);
  std::vector<const PointCloud*> clouds;
  std::vector<TargetView> depth;
  for (const auto& v : ps.views) clouds.push_back(&v.cloud), depth.push_back(TargetView{scan.depth_intrinsics, v.raw_depth, scan.depth_scale, scan.range_offset});
  int not_applied = 0;
  for (int round = 0;; ++round) {
    takeSolution(solveWithout(T, rec.edges, left_out, gi, o.pose_graph), scan, rec);
    clock.lap("pose graph");
    if (o.refinement.rounds > 0) not_applied = refineViews(ps, scan, o, rec), clock.lap("multiview refinement");
    // Not for a turntable: measured on the bench's 24-step clutter scan, two views within 0.09° /
    // 1.4 mm of the truth were seen through at 16–17 % (the depth images hold the static
    // background, which does not turn with the plant) — a check there needs the moving pixels.
    if (!o.check_view_consistency || ps.turntable || round == kViewCheckRounds) break;
    const std::vector<ViewDisagreement> bad = disagreeingViews(clouds, depth, rec.T_world_cam, rec.registered, o.view_consistency);
    clock.lap("view check");
    if (bad.empty()) break;
    for (const auto& b : bad) left_out[size_t(b.view)] = true, rec.disagreeing.push_back(b);
  }
  if (not_applied > 0)
    rec.warnings.push_back("multiview refinement: " + std::to_string(not_applied) + " corrections larger than a refinement were not applied");
}

// A plant with its pot is a quarter to two thirds green (excess green, capture/excess_green.hpp;
// measured on simulated daylight-greenhouse models: a pepper with its terracotta pot 29 %, a
// sugarcane 59 %); a model with almost no green point holds something else than the plant —
// another object at the views' focus, or the room (the same greenhouse scan fused with its floor
// and hall: 1.5 %). Models that keep the room on purpose (floor_in_model, no isolation) are not
// warned about.
constexpr double kMinPlantModelGreenShare = 0.05;

void checkGreenness(const ReconstructionOptions& o, Reconstruction& rec) {
  rec.green_share = greenShare(rec.cloud);
  if (!rec.green_share || *rec.green_share >= kMinPlantModelGreenShare) return;
  if (o.floor_in_model || !o.preprocessing.isolate_plant) return;
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "the model is barely green (%.1f %% of its coloured points; a plant with its pot: 25-60 %%): it may hold "
                "something else than the plant: look at it, and give --crop where the isolation kept the wrong object",
                100 * *rec.green_share);
  rec.warnings.push_back(buf);
}

}  // namespace

int rejectEdges(Reconstruction& rec, const std::function<bool(size_t)>& pick, const std::function<void(ReconstructionEdge&)>& mark) {
  std::vector<ReconstructionEdge> kept;
  int moved = 0;
  for (size_t e = 0; e < rec.edges.size(); ++e) {
    if (!pick(e)) {
      kept.push_back(std::move(rec.edges[e]));
      continue;
    }
    mark(rec.edges[e]);
    rec.rejected.push_back(std::move(rec.edges[e])), ++moved;
  }
  rec.edges = std::move(kept);
  return moved;
}

Reconstruction reconstructScan(const Scan& scan, const ReconstructionOptions& o, const ReconstructionInputs& in) {
  const std::vector<Eigen::Isometry3d>* ceiling_poses = in.ceiling_poses ? &*in.ceiling_poses : nullptr;
  const size_t n = scan.frames.size();
  if (n < 2) throw InputError(scan.root.string() + ": a reconstruction needs at least two frames (the scan has " +
                                      std::to_string(n) + ")");
  if (ceiling_poses && ceiling_poses->size() != n)
    throw std::invalid_argument(scan.root.string() + ": the ceiling needs one pose per frame");
  Reconstruction rec;
  StageClock clock(rec.times);
  auto progress = [&](const std::string& s, int d, int t) {
    if (o.progress) o.progress(s, d, t);
  };
  // 1. Frames, static background, preprocessing.
  PreparedScan ps = detail::prepareViews(scan, o, rec);
  std::vector<PreparedView>& views = ps.views;
  rec.turntable = ps.turntable;
  clock.lap("load + preprocess");

  // 2. Odometry along the frame order; 3. loop closures (fuse/loop_closures.hpp: views that look
  // alike; on scans of few views, the wide pairs too).
  ScanRegistration sr{scan, ps, o, rec};
  const OdometryChains odometry = runOdometry(sr, progress);
  clock.lap("odometry");
  // Knows where the plant stands, and the registration sweeps the turn about it (gnc-icp, as
  // register/gnc_icp.cpp proposes it): pairs at wide baselines register.
  const bool sweeps = o.registration.method == RegistrationMethod::GncIcp && o.registration.gnc.plant_sweep_step_deg > 0;
  std::vector<bool> sweepable;
  for (const auto& v : views) sweepable.push_back(sweeps && v.up && v.axis_point);
  registerLoopClosures(sr, loopClosureCandidates(odometry, sweepable, o.loop_closures), progress);
  if (!ps.turntable && !scan.hasKnownPoses()) checkScanTurns(o.scan_turns, rec);
  addGivenEdges(in, rec);
  clock.lap("loop closures");

  // 4. The pose graph, the multiview refinement, and the views checked against their neighbours.
  PoseGraphInputs gi;
  // A turntable's camera does not move against its floor: no floor in its pose graph.
  if (o.floor_constraints && !ps.turntable)
    for (const auto& v : views) gi.floor_planes.push_back(v.floor);
  if (o.check_cycles) checkEdgeCycles(o, rec), clock.lap("cycle check");
  if (o.check_corroboration && !scan.hasKnownPoses()) leaveOutUncorroboratedEdges(rec);
  std::vector<bool> unblamed;
  for (const auto& e : rec.edges) unblamed.push_back(!e.cycle_inconsistent);
  std::vector<Eigen::Isometry3d> T = joinChains(odometry, graphEdges(rec), unblamed);
  if (scan.hasKnownPoses()) {
    for (const auto& f : scan.frames) gi.priors.push_back(f.T_world_cam_known);
    for (size_t i = 0; i < n; ++i) T[i] = *scan.frames[i].T_world_cam_known;
  }
  rec.registered_on_surroundings =
      std::any_of(views.begin(), views.end(), [](const PreparedView& v) { return !v.surroundings.empty(); });
  placeViews(T, ps, scan, gi, o, rec, clock);
  for (auto& v : views) v.surroundings = PointCloud{};  // registered: only the plant is fused
  if (o.floor_in_model) detail::putFloorsBack(scan, ps);  // ... or the plant with the floor

  // 5. Fusion of the registered views (turntable: with what is round about the axis).
  if (ps.turntable && o.restore_axis) {
    detail::restoreAxisPixels(scan, ps, rec.T_world_cam, rec.registered, o, rec);
    clock.lap("turntable axis");
  }
  const std::vector<PreparedView> plant = detail::isolatedViews(scan, views, rec.T_world_cam, rec.registered, o, &rec.isolation);
  rec.isolation.keep.clear();
  clock.lap("plant isolation");
  detail::fuseViews(scan, plant, o, rec, clock);
  if (ceiling_poses) {
    rec.ceiling = fuseCeiling(scan, ps, *ceiling_poses, o);
    clock.lap("ceiling (true poses)");
  }

  // 6. Every output in the plant frame (z up), when the floor tells where up is.
  if (scan.hasKnownPoses()) {
    rec.frame.up = UpSource::KnownPoses;
  } else {
    std::vector<std::optional<Eigen::Vector4d>> floors;
    for (const auto& v : views) floors.push_back(v.floor);
    rec.frame = plantFrameFromFloor(rec.T_world_cam, rec.registered, floors, rec.cloud);
    for (auto& P : rec.T_world_cam) P = rec.frame.T_plant_world * P;
    rec.cloud.transform(rec.frame.T_plant_world);
    rec.mesh.transform(rec.frame.T_plant_world);
  }
  if (o.crop) {  // 7. The crop box, in the model frame or the model's first camera's.
    const size_t first = rec.components.empty() || rec.components[0].empty() ? 0 : size_t(rec.components[0][0]);
    rec.crop = cropModel(*o.crop, rec.T_world_cam[first], rec.cloud, rec.mesh);
  }
  checkGreenness(o, rec);
  rec.diagnosis = diagnoseCapture(rec, o.mesh_min_views);
  return rec;
}

Reconstruction fuseWithPoses(const Scan& scan, const std::vector<Eigen::Isometry3d>& T_world_cam,
                             const ReconstructionOptions& o) {
  if (T_world_cam.size() != scan.frames.size())
    throw std::invalid_argument(scan.root.string() + ": fuseWithPoses needs one pose per frame");
  Reconstruction rec;
  StageClock clock(rec.times);
  PreparedScan ps = detail::prepareViews(scan, o, rec);
  rec.turntable = ps.turntable;
  clock.lap("load + preprocess");
  rec.T_world_cam = T_world_cam;
  rec.registered.assign(T_world_cam.size(), true);
  if (o.floor_in_model) detail::putFloorsBack(scan, ps);
  if (ps.turntable && o.restore_axis) detail::restoreAxisPixels(scan, ps, rec.T_world_cam, rec.registered, o, rec);
  detail::fuseViews(scan, detail::isolatedViews(scan, ps.views, rec.T_world_cam, rec.registered, o, &rec.isolation), o, rec, clock);
  rec.isolation.keep.clear();
  return rec;
}

}  // namespace plantrec
