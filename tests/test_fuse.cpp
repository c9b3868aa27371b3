// fuse/ and eval/: pose graph, fusion, the whole reconstruction against ground truth.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <random>

#include "capture/scan.hpp"
#include "capture/image_io.hpp"
#include "capture/surface_model.hpp"
#include "eval/reconstruction_evaluation.hpp"
#include "eval/pose_error.hpp"
#include "eval/trajectory_error.hpp"
#include "fuse/capture_diagnosis.hpp"
#include "fuse/cycle_check.hpp"
#include "fuse/loop_closures.hpp"
#include "fuse/mesh_decimation.hpp"
#include "fuse/multiview_refinement.hpp"
#include "fuse/plant_isolation.hpp"
#include "fuse/pose_graph.hpp"
#include "fuse/reconstruction.hpp"
#include "fuse/tsdf_volume.hpp"
#include "fuse/uncorroborated_edges.hpp"
#include "fuse/view_consistency.hpp"
#include "fuse/view_preparation.hpp"
#include "capture/view_preprocessing.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"
#include "sim/view_planner.hpp"
#include "test_support.hpp"

using namespace plantrec;
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d pose(double yaw, double x, double y) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

// A simulated orbit scan of sugarcane plant `seed` on `plan`, written into `dir`.
Scan sugarcaneOrbit(const fs::path& dir, uint64_t seed, const OrbitPlan& plan) {
  const auto plant = generatePlant(plantSpecies("sugarcane"), seed);
  ScanSimulationOptions o;
  o.orbit = plan;
  simulateScan(plant.model, &plant.traits, o, dir);
  return openScan(dir);
}
OrbitPlan ringOf(int views, double height = 0.8) {
  OrbitPlan p;
  p.views_per_ring = views;
  p.ring_heights = {height};
  return p;
}

// One simulated orbit scan shared by the tests below (written once).
const fs::path& orbitScan() {
  static test::TempDir dir("fuse-orbit");
  static bool made = false;
  if (!made) sugarcaneOrbit(dir.path(), 21, ringOf(8)), made = true;
  return dir.path();
}

// A simulated turntable scan of a sugarcane (plant `seed`, `steps` per turn) written into `dir`.
Scan turntableScan(const fs::path& dir, uint64_t seed, int steps) {
  const auto plant = generatePlant(plantSpecies("sugarcane"), seed);
  ScanSimulationOptions so;
  TurntablePlan t;
  t.steps = steps;
  so.turntable = t;
  simulateScan(plant.model, &plant.traits, so, dir);
  return openScan(dir);
}

std::vector<Eigen::Isometry3d> truthOf(const Scan& s) {
  std::vector<Eigen::Isometry3d> t;
  for (const auto& f : s.frames) t.push_back(*f.T_world_cam_truth);
  return t;
}

// The faces of a 30 x 20 x 10 cm box on a 3 mm grid, as seen from `views` cameras 30° apart on a
// circle of 1 m about it (each view holds the whole box, in its camera frame, with normals).
struct BoxViews {
  std::vector<PointCloud> clouds;
  std::vector<Eigen::Isometry3d> T_world_cam;
  std::vector<const PointCloud*> views() const {
    std::vector<const PointCloud*> v;
    for (const auto& c : clouds) v.push_back(&c);
    return v;
  }
};
BoxViews boxViews(int views) {
  const PointCloud world = test::boxSurface({0.15f, 0.10f, 0.05f}, 0.003f);
  BoxViews out;
  for (int k = 0; k < views; ++k) {
    const double phi = k * M_PI / 6;
    const Eigen::Vector3d c(std::cos(phi), std::sin(phi), 0.3), z = -c.normalized();
    const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized(), y = z.cross(x);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() << x, y, z;
    T.translation() = c;
    PointCloud cam = world;
    cam.transform(T.inverse());
    out.clouds.push_back(cam);
    out.T_world_cam.push_back(T);
  }
  return out;
}

Eigen::Isometry3d nudged(const Eigen::Isometry3d& T, double deg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
  d.linear() = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  d.translation() = t;
  return T * d;
}

}  // namespace

TEST(MultiviewRefinement, AViewSlightlyOffComesBackOntoTheOthersAndTheFirstHoldsTheGauge) {
  const BoxViews box = boxViews(6);
  std::vector<Eigen::Isometry3d> T = box.T_world_cam;
  T[3] = nudged(T[3], 0.4, Eigen::Vector3d(0.003, -0.002, 0.001));
  const MultiviewRefinementOptions o;
  const auto r = refineViewsAgainstModel(box.views(), T, std::vector<bool>(6, true), o);
  EXPECT_EQ(r.corrections_rejected, 0);
  EXPECT_TRUE(r.T_world_cam[0].isApprox(box.T_world_cam[0]));
  const PoseError e = poseError(r.T_world_cam[3], box.T_world_cam[3]);
  EXPECT_LT(e.rotation_deg, 0.05);
  EXPECT_LT(e.translation_mm, 0.3);
  // The views that were right stay near: a round measures every correction from the same poses,
  // so the others, whose models hold the wrong view (all of them within 90°), follow it a little:
  // by less than a twentieth of its 3.7 mm.
  for (int v : {1, 2, 4, 5}) {
    const PoseError ev = poseError(r.T_world_cam[size_t(v)], box.T_world_cam[size_t(v)]);
    EXPECT_LT(ev.rotation_deg, 0.05) << "view " << v;
    EXPECT_LT(ev.translation_mm, 0.2) << "view " << v;
  }
}

TEST(MultiviewRefinement, ACorrectionLargerThanARefinementIsNotAppliedAndIsCounted) {
  const BoxViews box = boxViews(4);
  std::vector<Eigen::Isometry3d> T = box.T_world_cam;
  T[2] = nudged(T[2], 0.0, Eigen::Vector3d(0.02, 0, 0));  // 2 cm: more than max_correction_m
  const auto r = refineViewsAgainstModel(box.views(), T, std::vector<bool>(4, true), MultiviewRefinementOptions{});
  EXPECT_GE(r.corrections_rejected, 1);
  EXPECT_TRUE(r.T_world_cam[2].isApprox(T[2]));
}

TEST(MultiviewRefinement, UnregisteredViewsNeitherMoveNorPullOnTheOthers) {
  const BoxViews box = boxViews(4);
  std::vector<Eigen::Isometry3d> T = box.T_world_cam;
  T[1] = nudged(T[1], 5.0, Eigen::Vector3d(0.05, 0, 0));  // wrong, and not registered
  const auto r = refineViewsAgainstModel(box.views(), T, {true, false, true, true}, MultiviewRefinementOptions{});
  EXPECT_TRUE(r.T_world_cam[1].isApprox(T[1]));
  for (int v : {2, 3}) EXPECT_LT(poseError(r.T_world_cam[size_t(v)], box.T_world_cam[size_t(v)]).rotation_deg, 0.01);
}

TEST(PoseGraph, AWrongEdgeIsSwitchedOffAndTheRestHolds) {
  // A square of four poses with all relative edges right but one, which is off by 20 cm.
  const std::vector<Eigen::Isometry3d> truth{pose(0, 0, 0), pose(0.5, 1, 0), pose(1.0, 1, 1), pose(1.5, 0, 1)};
  std::vector<PoseGraphEdge> edges;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      PoseGraphEdge e;
      e.source = j, e.target = i;
      e.T_target_source = truth[size_t(i)].inverse() * truth[size_t(j)];
      e.information *= 1000;
      edges.push_back(e);
    }
  edges[2].T_target_source.translation() += Eigen::Vector3d(0.2, 0, 0);  // 3 -> 0 is wrong
  std::vector<Eigen::Isometry3d> initial = truth;
  for (auto& T : initial) T.translation() += Eigen::Vector3d(0.05, -0.03, 0.02);
  initial[0] = truth[0];
  const PoseGraphResult r = optimizePoseGraph(initial, edges);
  EXPECT_FALSE(r.edge_kept[2]);
  for (size_t e = 0; e < edges.size(); ++e)
    if (e != 2) {
      EXPECT_TRUE(r.edge_kept[e]) << e;
    }
  for (size_t i = 0; i < 4; ++i) EXPECT_LT((r.T_world_cam[i].translation() - truth[i].translation()).norm(), 1e-4);
  ASSERT_EQ(r.components.size(), 1u);
}

TEST(PoseGraph, ViewsWithoutEdgesAreReportedAsTheirOwnComponent) {
  std::vector<PoseGraphEdge> edges(1);
  edges[0].source = 1, edges[0].target = 0, edges[0].T_target_source = pose(0.1, 0.2, 0);
  const PoseGraphResult r = optimizePoseGraph({pose(0, 0, 0), pose(0, 0, 0), pose(0, 0, 0)}, edges);
  ASSERT_EQ(r.components.size(), 2u);
  EXPECT_EQ(r.components[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(r.components[1], (std::vector<int>{2}));
}

// A ring of cameras at `height` above the floor z = 0, looking at the plant axis (x right,
// y down, z forward), and the floor each of them sees (n·x + d = 0 in its frame, d > 0).
std::vector<Eigen::Isometry3d> ringCameras(int n, double radius, double height, double look_at) {
  std::vector<Eigen::Isometry3d> T(size_t(n), Eigen::Isometry3d::Identity());
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d c(radius * std::cos(a), radius * std::sin(a), height);
    const Eigen::Vector3d z = (Eigen::Vector3d(0, 0, look_at) - c).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
    T[size_t(i)].linear() << x, z.cross(x), z;
    T[size_t(i)].translation() = c;
  }
  return T;
}
Eigen::Vector4d planeSeenBy(const Eigen::Isometry3d& T_world_cam, const Eigen::Vector4d& world_plane) {
  const Eigen::Vector3d n = T_world_cam.linear().transpose() * world_plane.head<3>();
  return Eigen::Vector4d(n.x(), n.y(), n.z(), world_plane.head<3>().dot(T_world_cam.translation()) + world_plane[3]);
}
// Edges between neighbours and second neighbours of a ring, measured as if every camera were
// tilted by `tilt_deg` about its own x axis: consistent with one another, so the edges alone
// cannot tell (the bias the registrations of a noisy scan share).
std::vector<PoseGraphEdge> tiltedRingEdges(const std::vector<Eigen::Isometry3d>& T, double tilt_deg) {
  Eigen::Isometry3d tilt = Eigen::Isometry3d::Identity();
  tilt.linear() = Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  std::vector<PoseGraphEdge> edges;
  const int n = int(T.size());
  for (int i = 0; i < n; ++i)
    for (int step : {1, 2}) {
      PoseGraphEdge e;
      e.source = (i + step) % n, e.target = i;
      e.T_target_source = (T[size_t(i)] * tilt).inverse() * (T[size_t(e.source)] * tilt);
      e.information *= 1e4;
      edges.push_back(e);
    }
  return edges;
}
double maxRotationError(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& truth) {
  double worst = 0;
  for (size_t i = 0; i < est.size(); ++i) worst = std::max(worst, poseError(est[i], truth[i]).rotation_deg);
  return worst;
}

TEST(PoseGraph, TheFloorEveryViewSawHoldsTheTiltThatRelativePosesShareUnseen) {
  const auto truth = ringCameras(12, 1.4, 0.6, 0.45);
  const auto edges = tiltedRingEdges(truth, 0.3);
  PoseGraphInputs o;
  const PoseGraphResult without = optimizePoseGraph(truth, edges, o);
  for (const auto& T : truth) o.floor_planes.push_back(planeSeenBy(T, Eigen::Vector4d(0, 0, 1, 0)));
  const PoseGraphResult with = optimizePoseGraph(truth, edges, o);
  const double e_without = maxRotationError(without.T_world_cam, truth), e_with = maxRotationError(with.T_world_cam, truth);
  EXPECT_GT(e_without, 0.3) << "the shared tilt goes through the edges into the poses";
  EXPECT_LT(e_with, e_without / 3) << "the floor takes it out";
  ASSERT_TRUE(with.floor_world);
  EXPECT_GT(with.floor_world->head<3>().dot(Eigen::Vector3d::UnitZ()), std::cos(0.1 * M_PI / 180));
  EXPECT_NEAR((*with.floor_world)[3], 0.0, 0.002);
  for (bool k : with.floor_kept) EXPECT_TRUE(k);
}

TEST(PoseGraph, AViewThatTookAWallForTheFloorIsLeftOutOfIt) {
  const auto truth = ringCameras(12, 1.4, 0.6, 0.45);
  const auto edges = tiltedRingEdges(truth, 0.0);  // exact edges
  PoseGraphInputs o;
  for (const auto& T : truth) o.floor_planes.push_back(planeSeenBy(T, Eigen::Vector4d(0, 0, 1, 0)));
  o.floor_planes[0] = planeSeenBy(truth[0], Eigen::Vector4d(-1, 0, 0, 2.0));  // view 0: the wall x = 2
  o.floor_planes[5] = std::nullopt;                                            // view 5: no plane at all
  const PoseGraphResult r = optimizePoseGraph(truth, edges, o);
  EXPECT_FALSE(r.floor_kept[0]);
  EXPECT_FALSE(r.floor_kept[5]);
  for (size_t i : {1, 2, 3, 4, 6, 7, 8, 9, 10, 11}) EXPECT_TRUE(r.floor_kept[i]) << i;
  EXPECT_LT(maxRotationError(r.T_world_cam, truth), 0.01);
}

TEST(PoseGraph, TwoViewsOfAFloorAreNotEnoughToUseIt) {
  const auto truth = ringCameras(12, 1.4, 0.6, 0.45);
  PoseGraphInputs o;
  o.floor_planes.assign(12, std::nullopt);
  for (size_t i : {3, 7}) o.floor_planes[i] = planeSeenBy(truth[i], Eigen::Vector4d(0, 0, 1, 0));
  const PoseGraphResult r = optimizePoseGraph(truth, tiltedRingEdges(truth, 0.0), o);
  for (bool k : r.floor_kept) EXPECT_FALSE(k);
  EXPECT_FALSE(r.floor_world);
}

// Edges as the reconstruction makes them on two rings of `n` (the upper ring turned by half a
// step): odometry along each ring, and from each upper view to the two lower views beside it;
// each measured from the truth with a small deterministic error (0.05° / 0.5 mm).
std::vector<PoseGraphEdge> twoRingEdges(const std::vector<Eigen::Isometry3d>& T, int n) {
  std::vector<PoseGraphEdge> edges;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 1);
  auto edge = [&](int source, int target) {
    PoseGraphEdge e;
    e.source = source, e.target = target;
    Eigen::Isometry3d err = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d w(noise(rng), noise(rng), noise(rng)), t(noise(rng), noise(rng), noise(rng));
    err.linear() = Eigen::AngleAxisd(0.05 * M_PI / 180, w.normalized()).toRotationMatrix();
    err.translation() = 0.0005 * t.normalized();
    e.T_target_source = err * T[size_t(target)].inverse() * T[size_t(source)];
    edges.push_back(e);
  };
  for (int i = 1; i < 2 * n; ++i) edge(i, i - 1);
  edge(n - 1, 0), edge(2 * n - 1, n);  // each ring closes
  for (int k = 0; k < n; ++k) edge(n + k, k), edge(n + k, (k + 1) % n);
  return edges;
}
std::vector<Eigen::Isometry3d> twoRings(int n) {
  std::vector<Eigen::Isometry3d> T = ringCameras(n, 1.4, 0.6, 0.45), upper = ringCameras(n, 1.4, 1.2, 0.45);
  const Eigen::Isometry3d half(Eigen::AngleAxisd(M_PI / n, Eigen::Vector3d::UnitZ()));
  for (auto& P : upper) T.push_back(half * P);
  return T;
}
// The slide of the real-capture issue: a pair 0.67° / 17.7 mm off that scored `ok`.
Eigen::Isometry3d slide() {
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.linear() = Eigen::AngleAxisd(0.67 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  S.translation() = Eigen::Vector3d(0.0177, 0, 0);
  return S;
}

TEST(CycleCheck, ASlidPairIsTheOneEdgeBlamedAndRightTrianglesAllClose) {
  const std::vector<Eigen::Isometry3d> T = twoRings(12);
  std::vector<PoseGraphEdge> edges = twoRingEdges(T, 12);
  const std::vector<bool> all(edges.size(), true);
  const CycleCheckResult right = checkCycles(edges, all);
  ASSERT_GE(right.triangles.size(), 24u) << "two rings make a triangle per upper view and lower pair";
  EXPECT_EQ(std::count(right.inconsistent.begin(), right.inconsistent.end(), true), 0);
  for (const auto& t : right.triangles) EXPECT_FALSE(t.failed) << t.a << "-" << t.b << "-" << t.c;
  // Slide the pair from upper view 15 to lower view 3 (in two triangles): it alone is blamed.
  auto is_wrong = [](const PoseGraphEdge& e) { return e.source == 15 && e.target == 3; };
  const size_t wrong = size_t(std::find_if(edges.begin(), edges.end(), is_wrong) - edges.begin());
  ASSERT_LT(wrong, edges.size());
  edges[wrong].T_target_source = slide() * edges[wrong].T_target_source;
  const CycleCheckResult r = checkCycles(edges, all);
  for (size_t e = 0; e < edges.size(); ++e)
    EXPECT_EQ(r.inconsistent[e], e == wrong) << edges[e].source << " -> " << edges[e].target;
  EXPECT_EQ(r.failed[wrong], r.cycles[wrong]);
  EXPECT_GE(r.cycles[wrong], 2);
}

TEST(CycleCheck, OneFailingTriangleAloneBlamesNothing) {
  // Three views, three edges, one of them slid: the triangle fails, but nothing says which.
  const std::vector<Eigen::Isometry3d> T = ringCameras(6, 1.4, 0.8, 0.45);
  std::vector<PoseGraphEdge> edges(3);
  const int views[3][2] = {{1, 0}, {2, 1}, {2, 0}};
  for (size_t k = 0; k < 3; ++k) {
    edges[k].source = views[k][0], edges[k].target = views[k][1];
    edges[k].T_target_source = T[size_t(views[k][1])].inverse() * T[size_t(views[k][0])];
  }
  edges[1].T_target_source = slide() * edges[1].T_target_source;
  const CycleCheckResult r = checkCycles(edges, std::vector<bool>(3, true));
  ASSERT_EQ(r.triangles.size(), 1u);
  EXPECT_TRUE(r.triangles[0].failed);
  EXPECT_EQ(std::count(r.inconsistent.begin(), r.inconsistent.end(), true), 0);
}

// The candidates as (source, target) pairs.
std::vector<std::pair<size_t, size_t>> pairsOf(const std::vector<LoopCandidate>& c) {
  std::vector<std::pair<size_t, size_t>> out;
  for (const auto& l : c) out.emplace_back(l.source, l.target);
  return out;
}

TEST(LoopClosures, AFourViewRingHasAllSixPairsWhereThePlantCanBeSwept) {
  const OdometryChains od{ringCameras(4, 1.3, 0.85, 0.45), std::vector<size_t>(4, 0)};
  using P = std::vector<std::pair<size_t, size_t>>;
  // The odometry's 1->0, 2->1, 3->2 and these: the diagonals and the ring's closure.
  EXPECT_EQ(pairsOf(loopClosureCandidates(od, std::vector<bool>(4, true))), (P{{2, 0}, {3, 0}, {3, 1}}));
  // Without the plant's axis nothing registers views 90 degrees apart: no pair is tried.
  EXPECT_TRUE(loopClosureCandidates(od, std::vector<bool>(4, false)).empty());
  for (const auto& l : loopClosureCandidates(od, std::vector<bool>(4, true))) {
    ASSERT_TRUE(l.guess) << "one chain: the odometry's poses guess";
    EXPECT_TRUE(l.guess->isApprox(od.T_world_cam[l.target].inverse() * od.T_world_cam[l.source], 1e-9));
  }
}

TEST(LoopClosures, WidePairsOnlyOnScansOfFewViews) {
  // 8 views 45 degrees apart: the ring's closure (45 degrees) and each view's 90 and 135 degree
  // pairs; 12 views 30 degrees apart: the closure only (the wide pairs cost 2-3x the time there).
  const OdometryChains eight{ringCameras(8, 1.3, 0.85, 0.45), std::vector<size_t>(8, 0)};
  const std::vector<LoopCandidate> c = loopClosureCandidates(eight, std::vector<bool>(8, true));
  EXPECT_EQ(c.size(), 1u + 1 + 2 * 4 + 1) << "7 -> 0 near; view 2 one wide, views 3-6 two, view 7 one";
  for (const auto& l : c) {
    const double a = opticalAxisAngleDeg(eight.T_world_cam[l.source], eight.T_world_cam[l.target]);
    EXPECT_LT(a, 136) << l.source << " -> " << l.target;
  }
  const OdometryChains twelve{ringCameras(12, 1.3, 0.85, 0.45), std::vector<size_t>(12, 0)};
  using P = std::vector<std::pair<size_t, size_t>>;
  EXPECT_EQ(pairsOf(loopClosureCandidates(twelve, std::vector<bool>(12, true))), (P{{11, 0}}));
}

TEST(LoopClosures, TwoRingsPairAcrossTheirRingsAndNeedNoWidePair) {
  // 2 x 12 views: the upper ring's views pair with the lower ring's within the near limit, so
  // every view is in two pairs at least without a wide one (no extra registrations on such scans).
  const std::vector<Eigen::Isometry3d> T = twoRings(12);
  const OdometryChains od{T, std::vector<size_t>(T.size(), 0)};
  const std::vector<LoopCandidate> c = loopClosureCandidates(od, std::vector<bool>(T.size(), true));
  ASSERT_FALSE(c.empty());
  for (const auto& l : c)
    EXPECT_LT(opticalAxisAngleDeg(T[l.source], T[l.target]), LoopClosureOptions{}.max_angle_deg) << l.source << " -> " << l.target;
  EXPECT_EQ(pairsOf(c), pairsOf(loopClosureCandidates(od, std::vector<bool>(T.size(), false))));
}

TEST(LoopClosures, ChainsBrokenByAFailedStepArePairedAcrossAndJoined) {
  // Views 0-1 one chain; the step 2 -> 1 failed with nothing to guess from: 2-3 a chain of its own,
  // placed from the identity.
  const std::vector<Eigen::Isometry3d> truth = ringCameras(4, 1.3, 0.85, 0.45);
  OdometryChains od{truth, {0, 0, 2, 2}};
  od.T_world_cam[2] = Eigen::Isometry3d::Identity();
  od.T_world_cam[3] = truth[2].inverse() * truth[3];
  const std::vector<LoopCandidate> c = loopClosureCandidates(od, std::vector<bool>(4, true));
  using P = std::vector<std::pair<size_t, size_t>>;
  EXPECT_EQ(pairsOf(c), (P{{2, 0}, {3, 1}, {3, 0}})) << "across chains: the nearest in frame order first";
  for (const auto& l : c) EXPECT_FALSE(l.guess) << l.source << " -> " << l.target << ": no pose to guess from across chains";
  // The edge 3 -> 0, right, joins the chains: every pose as the truth (view 0 the world).
  PoseGraphEdge e;
  e.source = 3, e.target = 0, e.T_target_source = truth[0].inverse() * truth[3];
  const std::vector<Eigen::Isometry3d> joined = joinChains(od, {e}, {true});
  for (size_t i = 0; i < 4; ++i) EXPECT_TRUE(joined[i].isApprox(truth[i], 1e-9)) << i;
  EXPECT_TRUE(joinChains(od, {e}, {false})[2].isApprox(Eigen::Isometry3d::Identity())) << "an unusable edge joins nothing";
}

// A world of labelled objects on the floor z = 0, seen by a ring of cameras aimed at the plant.
struct IsolationWorld {
  enum Part { Pot, Stem, FloatingLeaf, UnderPot, Box, Person, FloorRemnant };
  PointCloud points;
  std::vector<Part> part;
  void add(const PointCloud& c, Part p) {
    points.points.insert(points.points.end(), c.points.begin(), c.points.end());
    part.insert(part.end(), c.size(), p);
  }
};

IsolationWorld isolationWorld() {
  IsolationWorld w;
  w.add(test::boxSurface({0.1f, 0.1f, 0.1f}, 0.01f, {0, 0, 0.1f}), IsolationWorld::Pot);  // bottom face on the floor
  w.add(test::boxSurface({0.005f, 0.005f, 0.2f}, 0.005f, {0, 0, 0.4f}), IsolationWorld::Stem);
  // A leaf cut off by a dropout: 15 cm from the stem, in the air.
  w.add(test::boxSurface({0.1f, 0.02f, 0.005f}, 0.005f, {0.25f, 0, 0.45f}), IsolationWorld::FloatingLeaf);
  w.add(test::boxSurface({0.1f, 0.1f, 0.15f}, 0.01f, {0.6f, 0, 0.15f}), IsolationWorld::Box);  // 30 cm beside the pot
  w.add(test::boxSurface({0.2f, 0.15f, 0.9f}, 0.02f, {1.5f, 1.0f, 0.9f}), IsolationWorld::Person);
  PointCloud floor;
  for (float x = -0.05f; x <= 0.05f; x += 0.01f) floor.points.emplace_back(x, 0.02f, 0.01f);  // remnant under the pot
  w.add(floor, IsolationWorld::UnderPot);
  floor.points.clear();
  for (float x = 0.3f; x <= 0.5f; x += 0.01f) floor.points.emplace_back(x, 0.3f, 0.01f);  // remnant between the objects
  w.add(floor, IsolationWorld::FloorRemnant);
  return w;
}

TEST(PlantIsolation, KeepsThePlantWithWhatFloatsNearItAndDropsWhatStandsApartOnTheFloor) {
  const IsolationWorld w = isolationWorld();
  std::vector<Eigen::Isometry3d> T;
  std::vector<PointCloud> clouds;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * M_PI * k / 6;
    T.push_back(lookAt({1.2 * std::cos(a), 1.2 * std::sin(a), 0.8}, {0, 0, 0.3}));
    PointCloud c = w.points;
    c.transform(T.back().inverse());
    clouds.push_back(c);
  }
  std::vector<const PointCloud*> ptrs;
  for (const auto& c : clouds) ptrs.push_back(&c);
  std::vector<bool> registered(6, true);
  registered[5] = false;
  const PlantIsolationResult r = isolatePlantInWorld(ptrs, T, registered, Eigen::Vector3d::UnitZ(), 0.0);
  ASSERT_TRUE(r.applied);
  EXPECT_LT((r.focus - Eigen::Vector3d(0, 0, 0.3)).norm(), 1e-6);
  EXPECT_EQ(r.objects_kept, 2);  // the potted plant, the leaf
  for (size_t v = 0; v < 6; ++v)
    for (size_t i = 0; i < w.points.size(); ++i) {
      const bool plant = w.part[i] <= IsolationWorld::UnderPot;
      ASSERT_EQ(bool(r.keep[v][i]), plant && registered[v]) << "view " << v << ", point " << i << " of part " << int(w.part[i]);
    }
  // Cameras aimed at nothing (a point 3 m off) isolate nothing.
  std::vector<Eigen::Isometry3d> elsewhere;
  std::vector<PointCloud> seen_from_there;
  std::vector<const PointCloud*> there;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * M_PI * k / 6;
    elsewhere.push_back(lookAt({3 + 1.2 * std::cos(a), 3 + 1.2 * std::sin(a), 0.8}, {3, 3, 0.3}));
    seen_from_there.push_back(w.points);
    seen_from_there.back().transform(elsewhere.back().inverse());
  }
  for (const auto& c : seen_from_there) there.push_back(&c);
  EXPECT_FALSE(isolatePlantInWorld(there, elsewhere, registered, Eigen::Vector3d::UnitZ(), 0.0).applied);
  // Cameras that all look one way meet nowhere: nothing is dropped.
  const std::vector<Eigen::Isometry3d> parallel(6, T[0]);
  const PlantIsolationResult none = isolatePlantInWorld(ptrs, parallel, registered, Eigen::Vector3d::UnitZ(), 0.0);
  EXPECT_FALSE(none.applied);
  EXPECT_EQ(none.points_kept, none.points_in);
}

namespace {
// A daylight pepper among the clutter's boxes, one ring of `views` views 1.1 m out.
Scan pepperAmongBoxes(const test::TempDir& dir, const GeneratedPlant& plant, int views) {
  ScanSimulationOptions o;
  o.sensor.setAmbientPreset("daylight");
  o.surroundings = Surroundings::Clutter;
  OrbitPlan p;
  p.views_per_ring = views;
  p.ring_heights = {0.85};
  p.radius = 1.1;
  p.look_at = Eigen::Vector3d(0, 0, 0.3);
  o.orbit = p;
  return simulateScan(plant.model, &plant.traits, o, dir.path() / "scan");
}

// Points of `cloud`, moved by T, more than 3 cm outside the plant mesh's box.
size_t pointsAwayFromPlant(const PointCloud& cloud, const TriangleMesh& plant, const Eigen::Isometry3f& T) {
  Eigen::AlignedBox3f box;
  for (const auto& v : plant.vertices) box.extend(v);
  box.min() -= Eigen::Vector3f::Constant(0.03f), box.max() += Eigen::Vector3f::Constant(0.03f);
  size_t outside = 0;
  for (const auto& q : cloud.points) outside += !box.contains(T * q);
  return outside;
}
}  // namespace

TEST(Reconstruction, AClutteredScanFusedOnItsTruePosesHoldsThePlantNotTheBoxesBesideIt) {
  // Boxes stand 0.45-0.9 m from the pot (sim/surroundings.cpp); a view's own isolation merges some
  // of them with the plant (measured: 6,000 of a view's 14,000 points more than 0.5 m from the
  // axis); the world-space isolation must take them out of the model.
  test::TempDir dir("fuse-clutter");
  const auto plant = generatePlant(plantSpecies("pepper"), 1);
  const Scan scan = pepperAmongBoxes(dir, plant, 6);
  const Reconstruction rec = fuseWithPoses(scan, truthOf(scan), ReconstructionOptions{});
  ASSERT_TRUE(rec.isolation.applied);
  const size_t outside = pointsAwayFromPlant(rec.cloud, plant.model.mesh, Eigen::Isometry3f::Identity());
  EXPECT_LT(double(outside), 0.01 * double(rec.cloud.size())) << outside << " of " << rec.cloud.size() << " points away from the plant";
  EXPECT_GT(rec.cloud.size(), 5000u);
}

TEST(Reconstruction, ASmallPlantAmongBoxesRegistersOnWhatStandsNearIt) {
  // A 30 cm pepper seen from four sides 90 degrees apart in daylight: its leaves barely fix the
  // turn about its axis (on the plant alone, measured: 1 of 4 views registered, pairs 30 degrees
  // apart 0.3-8 degrees off); the boxes standing beside it, still while the camera moves round,
  // do. Every view registered within 1 degree / 5 mm, and the model is the plant's alone.
  test::TempDir dir("fuse-small-plant");
  const auto plant = generatePlant(plantSpecies("pepper"), 1);
  const Scan scan = pepperAmongBoxes(dir, plant, 4);
  const auto truth = truthOf(scan);
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{});
  EXPECT_TRUE(rec.registered_on_surroundings);
  for (size_t i = 0; i < rec.registered.size(); ++i) EXPECT_TRUE(rec.registered[i]) << "view " << i;
  const auto ev = evaluateReconstruction(rec.T_world_cam, truth, rec.registered, nullptr, &rec.cloud, plant.model.mesh);
  EXPECT_LT(ev.trajectory.max_rotation_deg, 1.0);
  EXPECT_LT(ev.trajectory.max_translation_mm, 5.0);
  // The model into the plant's frame by the trajectory's alignment.
  const size_t outside = pointsAwayFromPlant(rec.cloud, plant.model.mesh, ev.trajectory.T_truth_estimate.cast<float>());
  EXPECT_LT(double(outside), 0.02 * double(rec.cloud.size())) << outside << " of " << rec.cloud.size() << " points away from the plant";
}

TEST(ScanTurnCheck, AScanWhosePairsMostlyLeaveTheTurnFreeRaisesTheLine) {
  EXPECT_FALSE(freeTurnScanLine({0.21, 0.25, 0.6, 0.7, 0.8}).has_value()) << "the geometry fixes this scan's turns";
  EXPECT_FALSE(freeTurnScanLine({0.18, 0.19, 0.22}).has_value()) << "too few pairs to say";
  const auto line = freeTurnScanLine({0.16, 0.18, 0.19, 0.21, 0.24, 0.6});
  ASSERT_TRUE(line.has_value());
  EXPECT_GT(*line, 0.24);
}

namespace {

// Pepper seed 1 alone in the open daylight greenhouse (sensor seed `seed`), one ring of `views`
// at `height`, `radius` out, aimed at `look_at` (m).
Scan greenhousePepperScan(const fs::path& dir, int views, double height, double radius, double look_at, uint64_t seed = 1) {
  const auto plant = generatePlant(plantSpecies("pepper"), 1);
  ScanSimulationOptions o;
  o.sensor.setAmbientPreset("daylight");
  o.surroundings = Surroundings::Greenhouse;
  o.seed = seed;
  OrbitPlan p;
  p.views_per_ring = views;
  p.ring_heights = {height};
  p.radius = radius;
  p.look_at = Eigen::Vector3d(0, 0, look_at);
  o.orbit = p;
  return simulateScan(plant.model, &plant.traits, o, dir);
}

}  // namespace

TEST(Reconstruction, ASmallBroadleafLookedDownOnRegistersNoViewWrongly) {
  // A 30 cm pepper in an open daylight greenhouse from 1.3 m up, 0.8 m out: its flat leaves seen
  // from above turn onto themselves, and its pairs' turn sharpness sits round the pair line
  // (0.16-0.24). Measured without the scan-level check: 10 of 12 views registered, all 10 off
  // by more than 1 deg / 5 mm (the worst 1.5 deg / 17 mm).
  test::TempDir dir("fuse-pepper-from-above");
  const Scan scan = greenhousePepperScan(dir.path() / "scan", 12, 1.3, 0.8, 0.25);
  const auto truth = truthOf(scan);
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{});
  const auto ev = trajectoryError(rec.T_world_cam, truth, rec.registered);
  for (const PoseError& e : ev.per_view) {
    EXPECT_LT(e.rotation_deg, 1.0);
    EXPECT_LT(e.translation_mm, 5.0);
  }
  EXPECT_TRUE(std::any_of(rec.warnings.begin(), rec.warnings.end(),
                          [](const std::string& w) { return w.find("barely constrained in this scan") != std::string::npos; }));
}

TEST(TrajectoryError, AViewTurnedAboutTheSmallPlantMovesItsPointsLittle) {
  // Two cameras 1.1 m from the plant's axis; the second's estimate turned 0.5 deg about the axis:
  // its centre is 1.1 m * 0.5 deg = 9.6 mm off, the plant's points 0.1 m out move 0.87 mm.
  auto camera = [](double yaw) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = T.linear() * Eigen::Vector3d(1.1, 0, 0.5);
    return T;
  };
  const std::vector<Eigen::Isometry3d> truth{camera(0), camera(M_PI / 2)};
  const std::vector<Eigen::Isometry3d> estimate{camera(0), camera(M_PI / 2 + 0.5 * M_PI / 180)};
  const TrajectoryError e = trajectoryError(estimate, truth);
  ASSERT_EQ(e.per_view.size(), 2u);
  EXPECT_NEAR(e.per_view[1].translation_mm, 9.6, 0.1);
  std::vector<Eigen::Vector3f> plant;
  for (int k = 0; k < 36; ++k) {
    const double a = k * M_PI / 18;
    plant.emplace_back(float(0.1 * std::cos(a)), float(0.1 * std::sin(a)), 0.2f);
  }
  const std::vector<double> moved = surfaceDisplacementMm(estimate, truth, e, plant);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_NEAR(moved[0], 0.0, 1e-6);
  EXPECT_NEAR(moved[1], 0.87, 0.02);
}

TEST(UncorroboratedEdges, TheBridgesAreTheEdgesNoOtherPathJoins) {
  // 0 - 1 - 2, then the triangle 2 - 3 - 4, and 5 - 6 twice (two edges between the same views).
  const std::vector<bool> b = bridgeEdges({{1, 0}, {2, 1}, {3, 2}, {4, 3}, {4, 2}, {6, 5}, {5, 6}});
  EXPECT_EQ(b, (std::vector<bool>{true, true, false, false, false, true, true}));
}

TEST(UncorroboratedEdges, AnUncertainPairNoLoopRunsThroughPlacesNoView) {
  auto edge = [](int s, int t, Verdict v, EdgeOrigin origin = EdgeOrigin::Registered) {
    ReconstructionEdge e;
    e.edge.source = s, e.edge.target = t, e.origin = origin, e.pairwise.verdict = v;
    return e;
  };
  Reconstruction rec;
  // A triangle of uncertain pairs 0-1-2 (they confirm one another); view 3 hangs on an ok pair,
  // view 4 on an uncertain one, view 5 on a given one, view 6 on an uncertain one whose loop
  // through view 7 runs over an edge the cycle check blamed.
  rec.edges = {edge(1, 0, Verdict::Uncertain), edge(2, 1, Verdict::Uncertain), edge(2, 0, Verdict::Uncertain),
               edge(3, 2, Verdict::Ok),        edge(4, 3, Verdict::Uncertain), edge(5, 4, Verdict::Uncertain, EdgeOrigin::Given),
               edge(6, 0, Verdict::Uncertain), edge(7, 6, Verdict::Ok),        edge(7, 0, Verdict::Ok)};
  rec.edges.back().cycle_inconsistent = true;
  EXPECT_EQ(leaveOutUncorroboratedEdges(rec), 2);
  ASSERT_EQ(rec.rejected.size(), 2u);
  EXPECT_EQ(std::pair(rec.rejected[0].edge.source, rec.rejected[0].edge.target), std::pair(4, 3));
  EXPECT_EQ(std::pair(rec.rejected[1].edge.source, rec.rejected[1].edge.target), std::pair(6, 0));
  for (const auto& e : rec.rejected) EXPECT_TRUE(e.pairwise.hasDoubt(VerdictReason::Uncorroborated));
  EXPECT_EQ(rec.edges.size(), 7u);
  ASSERT_EQ(rec.warnings.size(), 1u);
  EXPECT_NE(rec.warnings[0].find("4 -> 3, 6 -> 0"), std::string::npos) << rec.warnings[0];
}

TEST(Reconstruction, FourViewsOfASmallBroadleafInDaylightCallNoWrongViewRegistered) {
  // A 30 cm pepper in the open daylight greenhouse, 4 views 90 deg apart: its loop closures leave
  // the turn free, and each view hangs on one uncertain neighbouring pair. Measured without the
  // check (noise seeds 1-4): 3, 2, 2, 3 views registered, 0, 1, 1, 1 of them 0.21-0.53 deg /
  // 5.3-16 mm off; seed 3 here (0.53 deg / 16 mm).
  test::TempDir dir("fuse-pepper-4");
  const Scan scan = greenhousePepperScan(dir.path() / "scan", 4, 0.85, 1.1, 0.3, 3);
  const auto truth = truthOf(scan);
  for (const bool check : {true, false}) {
    ReconstructionOptions ro;
    ro.check_corroboration = check;
    const Reconstruction rec = reconstructScan(scan, ro);
    const auto ev = trajectoryError(rec.T_world_cam, truth, rec.registered);
    const bool any_off = std::any_of(ev.per_view.begin(), ev.per_view.end(),
                                     [](const PoseError& e) { return e.rotation_deg > 1.0 || e.translation_mm > 5.0; });
    EXPECT_EQ(any_off, !check) << (check ? "a registered view is off" : "without the check no view is off: the test shows nothing");
  }
}

TEST(Reconstruction, APlantThatTurnsAgainstItsSurroundingsIsRegisteredOnItsOwn) {
  // A turntable scan read as an orbit (the static room stays, the plant turns): at a pose that
  // fits the room, the plants' own assessment tells that the plant moved against what stood near
  // it, and registration falls back to the plant alone (and says so). (Such a scan does not
  // register either way — the static pot and disc hold the plant's views together; a turntable
  // must be read as one, as the native layout and --static-background do.)
  test::TempDir dir("fuse-turning");
  const auto plant = generatePlant(plantSpecies("sugarcane"), 1);
  ScanSimulationOptions o;
  o.surroundings = Surroundings::Clutter;
  TurntablePlan t;
  t.steps = 8;
  o.turntable = t;
  const Scan scan = simulateScan(plant.model, &plant.traits, o, dir.path() / "scan");
  ReconstructionOptions ro;
  ro.static_background = false;
  const Reconstruction rec = reconstructScan(scan, ro);
  EXPECT_FALSE(rec.registered_on_surroundings);
}

TEST(ViewConsistency, AViewTurnedSixDegreesAboutThePlantIsTheOneLeftOut) {
  // The slide case: a pair that fits but is wrong places a view turned about the plant's axis.
  // The views next to it saw through its points there; at the true poses no view is contradicted.
  const Scan scan = openScan(orbitScan());
  ViewPreprocessingOptions p;
  p.remove_plane = true, p.isolate_plant = true, p.voxel_size = 0.004, p.max_depth = 2.5;
  std::vector<PointCloud> clouds;
  std::vector<TargetView> depth;
  std::vector<Eigen::Isometry3d> T;
  for (size_t i = 0; i < scan.frames.size(); ++i) {
    const Frame f = loadFrame(scan, i);
    clouds.push_back(preprocessView(f, scan, p));
    depth.push_back(TargetView{scan.depth_intrinsics, f.depth, scan.depth_scale});
    T.push_back(*scan.frames[i].T_world_cam_truth);
  }
  std::vector<const PointCloud*> ptrs;
  for (const auto& c : clouds) ptrs.push_back(&c);
  const std::vector<bool> all(T.size(), true);
  EXPECT_TRUE(disagreeingViews(ptrs, depth, T, all).empty());
  std::vector<Eigen::Isometry3d> slid = T;
  // About the plant's axis (z through the origin). Measured here: the view's share seen through
  // 0.065 at 2°, 0.149 at 4°, 0.207 at 6° — the check catches gross slides, not fine ones.
  slid[3] = Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitZ()) * slid[3];
  const auto bad = disagreeingViews(ptrs, depth, slid, all);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0].view, 3);
  EXPECT_EQ(bad[0].neighbours, 2);
  EXPECT_GT(bad[0].free_space, ViewConsistencyOptions{}.max_free_space);
}

namespace {
// A plane 1 m before a small camera, integrated once (read with `range_offset`) and meshed.
TriangleMesh meshedPlane(double range_offset) {
  CameraIntrinsics K;
  K.width = 160, K.height = 120, K.fx = K.fy = 150, K.cx = 79.5, K.cy = 59.5;
  TsdfOptions o;
  o.voxel = 0.005;
  o.truncation = 0.02;
  TsdfVolume v(o);
  v.integrate(test::planeDepth(K, 1.0), 1000.0, K, Eigen::Isometry3d::Identity(), cv::Mat(), range_offset);
  return v.extractMesh();
}
}  // namespace

TEST(TsdfVolume, APlaneSeenByTheCameraIsMeshedWhereItIs) {
  const TriangleMesh m = meshedPlane(0);
  ASSERT_GT(m.triangles.size(), 1000u);
  double worst = 0;
  for (const auto& p : m.vertices) worst = std::max(worst, std::abs(double(p.z()) - 1.0));
  EXPECT_LT(worst, 0.004);
}

TEST(TsdfVolume, ARangeOffsetMovesTheMeshedPlaneAlongTheRays) {
  // The same plane read with a range offset of -1 cm: meshed 1 cm nearer along each ray, so at
  // z = 1 - 0.01 / |ray| (rays have z = 1), not where the depth image says.
  const TriangleMesh m = meshedPlane(-0.01);
  ASSERT_GT(m.triangles.size(), 1000u);
  double worst = 0;
  for (const auto& p : m.vertices) {
    const double ray = Eigen::Vector3d(p.x() / p.z(), p.y() / p.z(), 1).norm();
    worst = std::max(worst, std::abs(double(p.z()) - (1.0 - 0.01 / ray)));
  }
  EXPECT_LT(worst, 0.004);
  double mean_z = 0;
  for (const auto& p : m.vertices) mean_z += p.z();
  EXPECT_LT(mean_z / double(m.vertices.size()), 0.9925) << "the plane stayed at 1 m: the offset was not applied";
}

TEST(MeshDecimation, AFineSphereKeepsItsShapeAndColoursWithFewerTriangles) {
  // A 10 cm sphere of ~80 k triangles, red above its equator, blue below; 1 cm cells.
  TriangleMesh m;
  const int rings = 200, sectors = 200;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / sectors;
      m.vertices.emplace_back(float(0.1 * std::sin(th) * std::cos(ph)), float(0.1 * std::sin(th) * std::sin(ph)), float(0.1 * std::cos(th)));
      m.colors.push_back(std::cos(th) > 0 ? Rgb{255, 0, 0} : Rgb{0, 0, 255});
    }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sectors; ++j) {
      const int a = i * sectors + j, b = i * sectors + (j + 1) % sectors;
      m.triangles.emplace_back(a, a + sectors, b);
      m.triangles.emplace_back(b, a + sectors, b + sectors);
    }
  const TriangleMesh d = decimateMesh(m, 0.01);
  ASSERT_GT(d.triangles.size(), 100u);
  EXPECT_LT(d.triangles.size(), m.triangles.size() / 10);
  ASSERT_EQ(d.colors.size(), d.vertices.size());
  for (size_t i = 0; i < d.vertices.size(); ++i) {
    EXPECT_NEAR(d.vertices[i].norm(), 0.1f, 0.004f);
    if (std::abs(d.vertices[i].z()) > 0.01f) {
      EXPECT_EQ(d.colors[i].r, d.vertices[i].z() > 0 ? 255 : 0);
    }
  }
  EXPECT_THROW(decimateMesh(m, 0.0001), std::invalid_argument);  // 2000 cells per side
  EXPECT_THROW(decimateMesh(m, std::nan("")), std::invalid_argument);
}

TEST(Reconstruction, ASimulatedOrbitScanComesOutWithEveryViewWithinHalfADegreeAnd3Millimetres) {
  const Scan scan = openScan(orbitScan());
  const auto truth = truthOf(scan);
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{}, ReconstructionInputs{{}, truth});
  for (bool r : rec.registered) EXPECT_TRUE(r);
  const auto ev = evaluateReconstruction(rec.T_world_cam, truth, rec.registered, &rec.mesh, &rec.cloud,
                                         loadSurfaceModel(orbitScan() / "groundtruth/mesh.glb").mesh);
  EXPECT_LT(ev.trajectory.max_rotation_deg, 0.5);
  EXPECT_LT(ev.trajectory.max_translation_mm, 3.0);
  EXPECT_EQ(rec.floor_views, 8) << "the simulated floor, seen by every view, holds them in the pose graph";
  ASSERT_TRUE(ev.cloud);
  EXPECT_GT(ev.cloud->scores[0].f, 0.85) << "F-score of the fused cloud at 5 mm";
  // And against the same fusion on the true poses, the ceiling — made from the reconstruction's
  // own prepared views, it is what fuseWithPoses makes from scratch.
  const Reconstruction ceiling = fuseWithPoses(scan, truth, ReconstructionOptions{});
  ASSERT_TRUE(rec.ceiling.has_value());
  EXPECT_EQ(rec.ceiling->cloud.size(), ceiling.cloud.size());
  EXPECT_EQ(rec.ceiling->mesh.triangles.size(), ceiling.mesh.triangles.size());
  const auto cev = evaluateReconstruction(truth, truth, {}, nullptr, &rec.ceiling->cloud,
                                          loadSurfaceModel(orbitScan() / "groundtruth/mesh.glb").mesh);
  EXPECT_GT(ev.cloud->scores[0].f, 0.97 * cev.cloud->scores[0].f);
}

TEST(Reconstruction, IsTheSameOnOneThreadAsOnTwo) {
  // Views are preprocessed, the odometry's two chains and the loop closures registered and views
  // refined on all threads, the mesh cut block by block: each on its own data, joined in a fixed
  // order.
  const Scan scan = openScan(orbitScan());
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Reconstruction one = reconstructScan(scan, ReconstructionOptions{});
  omp_set_num_threads(2);
  const Reconstruction two = reconstructScan(scan, ReconstructionOptions{});
  omp_set_num_threads(saved);
  ASSERT_EQ(one.T_world_cam.size(), two.T_world_cam.size());
  for (size_t i = 0; i < one.T_world_cam.size(); ++i)
    EXPECT_TRUE(one.T_world_cam[i].matrix() == two.T_world_cam[i].matrix()) << "view " << i;
  EXPECT_EQ(one.edges.size(), two.edges.size());
  EXPECT_EQ(one.cloud.points, two.cloud.points);
  EXPECT_EQ(one.mesh.vertices, two.mesh.vertices);
  EXPECT_EQ(one.mesh.triangles, two.mesh.triangles);
}

TEST(Reconstruction, TheModelStandsUprightInThePlantFrameOnTheFloor) {
  // The sugarcane of orbitScan (generated with seed 21): soil at z = 0, pot down to the floor.
  const Scan scan = openScan(orbitScan());
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{});
  ASSERT_EQ(rec.frame.up, UpSource::Floor);
  const TriangleMesh truth = loadSurfaceModel(orbitScan() / "groundtruth/mesh.glb").mesh;
  const double truth_height = truth.bounds().max().z() - truth.bounds().min().z();  // floor to top
  const Eigen::AlignedBox3f box = rec.cloud.bounds();
  EXPECT_NEAR(box.min().z(), 0.0, 0.03) << "the pot's foot on the floor (the floor band removes its last cm)";
  EXPECT_NEAR(box.max().z(), truth_height, 0.01) << "the top of the plant, 1 cm";
  // The pot (the lowest 15 cm) stands at the origin: its points' centre within 2 cm of the z axis.
  Eigen::Vector3d pot = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& p : rec.cloud.points)
    if (p.z() < 0.15f) pot += p.cast<double>(), ++n;
  ASSERT_GT(n, 100);
  pot /= n;
  EXPECT_LT(std::hypot(pot.x(), pot.y()), 0.02) << "the pot's centre " << pot.transpose();
  // x towards the first camera.
  const Eigen::Vector3d c0 = rec.T_world_cam[0].translation();
  EXPECT_GT(c0.x(), 0.5);
  EXPECT_NEAR(c0.y(), 0.0, 1e-6);
  // The camera of view 0 looks along its z: towards the plant, slightly down.
  EXPECT_LT(rec.T_world_cam[0].linear().col(2).x(), -0.5);
}

TEST(Reconstruction, AFloorKeptInTheModelIsStillFoundAndLeftOutOfRegistration) {
  // In a pair's clouds the floor lets the views turn and slide along it at a near-perfect fit;
  // registered on it, a 12-view sugarcane orbit came out "registered 12" with a view 168° off.
  // Kept in the model (plantrec reconstruct --keep-plane), the floor is still found: the views
  // are registered without it, the pose graph holds them to it, the model stands on it.
  const Scan scan = openScan(orbitScan());
  ReconstructionOptions o;
  o.floor_in_model = true;
  o.max_depth = 1.8;  // a ring of floor about 1 m wide around the plant, not the whole room
  o.tsdf.voxel = 0.006, o.tsdf.truncation = 0.018;
  const Reconstruction rec = reconstructScan(scan, o);
  for (bool r : rec.registered) EXPECT_TRUE(r);
  const auto ev = trajectoryError(rec.T_world_cam, truthOf(scan), rec.registered);
  EXPECT_LT(ev.max_rotation_deg, 0.5);
  EXPECT_LT(ev.max_translation_mm, 3.0);
  EXPECT_EQ(rec.floor_views, 8);
  ASSERT_EQ(rec.frame.up, UpSource::Floor);
  EXPECT_FALSE(rec.isolation.applied) << "the world-space isolation would drop the floor";
  // The model holds the floor: points at its height half a metre and more from the plant.
  size_t floor_points = 0;
  for (const auto& p : rec.cloud.points) floor_points += std::abs(p.z()) < 0.01f && std::hypot(p.x(), p.y()) > 0.5f;
  EXPECT_GT(floor_points, 5000u);
  size_t floor_vertices = 0;
  for (const auto& v : rec.mesh.vertices) floor_vertices += std::abs(v.z()) < 0.01f && std::hypot(v.x(), v.y()) > 0.5f;
  EXPECT_GT(floor_vertices, 5000u);
}

TEST(ModelCrop, AFirstViewBoxIsTakenInThatCamerasFrame) {
  // The first camera 1 m out along x, looking back along -x (its z), y down: in its frame the
  // model point (0, 0, 0.5) is 1 m ahead, 0.5 m up (y -0.5); (0.8, 0, 0) is 0.2 m ahead.
  Eigen::Isometry3d T_model_cam = Eigen::Isometry3d::Identity();
  T_model_cam.linear() << 0, 0, -1, 1, 0, 0, 0, -1, 0;  // columns: camera x, y, z in the model
  T_model_cam.translation() = Eigen::Vector3d(1, 0, 0);
  PointCloud cloud;
  cloud.points = {{0, 0, 0.5f}, {0.8f, 0, 0}};
  TriangleMesh mesh;
  ModelCrop crop;
  crop.box = Eigen::AlignedBox3f(Eigen::Vector3f(-0.3f, -1, 0.6f), Eigen::Vector3f(0.3f, 1, 1.5f));  // 0.6-1.5 m ahead
  crop.frame = CropFrame::FirstView;
  PointCloud c = cloud;
  const ModelCropResult r = cropModel(crop, T_model_cam, c, mesh);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], cloud.points[0]) << "kept in the model frame, not moved into the camera's";
  EXPECT_TRUE(r.applied);
  EXPECT_EQ(r.points_in, 2u);
  EXPECT_EQ(r.points_kept, 1u);
  crop.frame = CropFrame::Model;  // the same box in the model frame holds neither
  c = cloud;
  cropModel(crop, T_model_cam, c, mesh);
  EXPECT_TRUE(c.empty());
}

TEST(Reconstruction, ATurntableScanKeepsThePotAndStalkThatLookStaticAboutTheAxis) {
  // Removing the static background of a turntable scan also removes what is round about the
  // axis (pot, stalk base); once the poses are known it comes back, and the turntable disc
  // under the pot does not.
  test::TempDir dir("fuse-turntable");
  const Scan scan = turntableScan(dir.path(), 23, 12);
  ASSERT_EQ(scan.rig, Rig::Turntable);
  const auto truth = truthOf(scan);
  ReconstructionOptions without;
  without.restore_axis = false;
  const Reconstruction removed = fuseWithPoses(scan, truth, without), restored = fuseWithPoses(scan, truth, ReconstructionOptions{});
  const TriangleMesh gt = loadSurfaceModel(dir.path() / "groundtruth/mesh.glb").mesh;
  const auto a = evaluateReconstruction(truth, truth, {}, nullptr, &removed.cloud, gt);
  const auto b = evaluateReconstruction(truth, truth, {}, nullptr, &restored.cloud, gt);
  const FScore& before = a.cloud->scores[1];  // at 10 mm
  const FScore& after = b.cloud->scores[1];
  EXPECT_GT(after.recall, before.recall + 0.15) << "recall at 10 mm: " << before.recall << " -> " << after.recall;
  EXPECT_GT(after.precision, 0.85) << "the turntable disc must stay out";
  EXPECT_GT(after.f, before.f);
  ASSERT_TRUE(restored.axis_pixels_restored.has_value()) << "no turntable axis found";
  EXPECT_GT(*restored.axis_pixels_restored, 0u);
  EXPECT_FALSE(removed.axis_pixels_restored.has_value());
}

TEST(Reconstruction, ATurntableModelStandsUprightOnItsDisc) {
  // The floor a fixed camera sees is perpendicular to the turntable's axis: one plane in the
  // turning plant's world from every view, so it gives the up direction there too.
  test::TempDir dir("fuse-turntable-frame");
  const Reconstruction rec = reconstructScan(turntableScan(dir.path(), 24, 24), ReconstructionOptions{});
  ASSERT_EQ(rec.frame.up, UpSource::Floor);
  const TriangleMesh truth = loadSurfaceModel(dir.path() / "groundtruth/mesh.glb").mesh;
  // The simulated disc is 3 cm thick: the pot stands on it, 3 cm above the floor.
  const double top = truth.bounds().max().z() - truth.bounds().min().z() + 0.03;
  EXPECT_NEAR(rec.cloud.bounds().max().z(), top, 0.01);
  EXPECT_GT(rec.cloud.bounds().min().z(), -0.01) << "nothing below the floor";
}

TEST(Reconstruction, AnInjectedWrongEdgeIsRejectedAndTheResultStaysRight) {
  const Scan scan = openScan(orbitScan());
  PoseGraphEdge wrong;
  wrong.source = 4, wrong.target = 0;
  wrong.T_target_source = pose(1.0, 0.3, 0.1);
  wrong.information = Eigen::Matrix<double, 6, 6>::Identity() * 5000;
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{}, ReconstructionInputs{{wrong}, std::nullopt});
  bool found = false;
  for (const auto& e : rec.edges)
    if (e.origin == EdgeOrigin::Given) {
      found = true;
      EXPECT_FALSE(e.kept) << "the wrong edge was kept";
    }
  EXPECT_TRUE(found);
  const auto ev = trajectoryError(rec.T_world_cam, truthOf(scan), rec.registered);
  EXPECT_LT(ev.max_rotation_deg, 0.5);
  EXPECT_LT(ev.max_translation_mm, 3.0);
}

TEST(Reconstruction, APairThatFitsWellButSlidIsLeftOutByTheCycleCheck) {
  // Two rings of 6: the upper views close triangles with the lower ones. Beside the registered
  // pair 7 -> 1 comes a given one, slid as the real-capture issue's was (0.67° / 17.7 mm):
  // every triangle through it fails to close, so it stays out of the pose graph.
  test::TempDir dir("fuse-cycle-slide");
  OrbitPlan two_rings;  // the default heights
  two_rings.views_per_ring = 6;
  const Scan scan = sugarcaneOrbit(dir.path(), 21, two_rings);
  const auto truth = truthOf(scan);
  PoseGraphEdge slid;
  slid.source = 7, slid.target = 1;
  slid.T_target_source = slide() * truth[1].inverse() * truth[7];
  slid.information = Eigen::Matrix<double, 6, 6>::Identity() * 5000;
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{}, ReconstructionInputs{{slid}, std::nullopt});
  EXPECT_GE(rec.cycle_check.triangles, 6);
  const auto given = std::find_if(rec.edges.begin(), rec.edges.end(), [](const auto& e) { return e.origin == EdgeOrigin::Given; });
  ASSERT_NE(given, rec.edges.end());
  EXPECT_GE(given->cycles, 2);
  EXPECT_TRUE(given->cycle_inconsistent) << given->failed_cycles << " of " << given->cycles << " triangles failed";
  EXPECT_FALSE(given->kept);
  for (const auto& e : rec.edges)
    if (e.origin == EdgeOrigin::Registered) {
      EXPECT_FALSE(e.cycle_inconsistent) << e.edge.source << " -> " << e.edge.target;
    }
  const auto ev = trajectoryError(rec.T_world_cam, truth, rec.registered);
  EXPECT_LT(ev.max_rotation_deg, 0.5);
  EXPECT_LT(ev.max_translation_mm, 3.0);
}

TEST(Reconstruction, AViewThatSharesNothingIsReportedUnregistered) {
  // The orbit scan plus a frame of an empty room: it cannot be registered and must not be fused.
  test::TempDir dir("fuse-stray");
  fs::copy(orbitScan(), dir.path(), fs::copy_options::recursive);
  Scan s = openScan(dir.path());
  FrameFiles stray = s.frames.back();
  stray.index = int(s.frames.size());
  stray.depth = dir / "depth/stray.png";
  stray.color.clear();
  cv::Mat wall(424, 512, CV_16UC1, cv::Scalar(0));
  wall(cv::Rect(100, 100, 200, 150)).setTo(1500);  // a box nothing else saw
  writeImageAtomic(stray.depth, wall);
  s.frames.push_back(stray);
  for (auto& f : s.frames) f.T_world_cam_truth.reset(), f.color.clear();
  const Reconstruction rec = reconstructScan(s, ReconstructionOptions{});
  EXPECT_FALSE(rec.registered.back());
  EXPECT_GE(rec.components.size(), 2u);
  for (size_t i = 0; i + 1 < rec.registered.size(); ++i) EXPECT_TRUE(rec.registered[i]) << i;
}

TEST(Reconstruction, WhenTheFirstViewFailsTheLargestGroupMakesTheModelAndTheReportSaysWhy) {
  // A stray frame (a box nothing else saw) as view 0, then the orbit scan: the eight views that
  // agree make the model, anchored at their first; view 0 is left out with the pairs tried.
  test::TempDir dir("fuse-stray-first");
  fs::copy(orbitScan(), dir.path(), fs::copy_options::recursive);
  Scan s = openScan(dir.path());
  FrameFiles stray = s.frames.front();
  stray.depth = dir / "depth/stray.png";
  stray.color.clear();
  cv::Mat box(424, 512, CV_16UC1, cv::Scalar(0));
  box(cv::Rect(100, 100, 200, 150)).setTo(1500);
  writeImageAtomic(stray.depth, box);
  s.frames.insert(s.frames.begin(), stray);
  for (auto& f : s.frames) f.color.clear();
  const Reconstruction rec = reconstructScan(s, ReconstructionOptions{});
  ASSERT_GE(rec.components.size(), 2u);
  EXPECT_EQ(rec.components[0].size(), s.frames.size() - 1);
  EXPECT_FALSE(rec.registered[0]);
  EXPECT_EQ(rec.frame.up, UpSource::Floor);
  ASSERT_EQ(rec.diagnosis.dropped.size(), 1u);
  EXPECT_EQ(rec.diagnosis.dropped[0].view, 0);
  EXPECT_FALSE(rec.diagnosis.dropped[0].reason.empty());
  const auto ev = trajectoryError(rec.T_world_cam, truthOf(s), rec.registered);
  EXPECT_LT(ev.max_rotation_deg, 0.5);
  EXPECT_LT(ev.max_translation_mm, 3.0);
}

TEST(Reconstruction, CoverageCountsTheSurfaceOneViewSaw) {
  // Eight views 45 degrees apart see most of the plant twice; two of them, 90 degrees apart,
  // see most of it once — and the diagnosis advises more views.
  Scan all = openScan(orbitScan());
  const Reconstruction full = reconstructScan(all, ReconstructionOptions{});
  Scan two = all;
  two.frames = {all.frames[0], all.frames[2]};
  const Reconstruction sparse = reconstructScan(two, ReconstructionOptions{});
  EXPECT_LT(full.coverage.seenOnceShare(), 0.3);
  EXPECT_GT(sparse.coverage.seenOnceShare(), full.coverage.seenOnceShare() + 0.2);
  bool advised = false;
  for (const auto& a : sparse.diagnosis.advice) advised |= a.find("seen by one view only") != std::string::npos;
  EXPECT_TRUE(advised);
  EXPECT_TRUE(full.diagnosis.advice.empty());
}

TEST(Reconstruction, OneDepthLimitGovernsPreprocessingAndFusion) {
  // A plant 3.4 m from the cameras: beyond the default 2.5 m nothing is fused; with max_depth
  // 4.2 both preprocessing and the TSDF take it (the TSDF kept its own 2.5 m once).
  test::TempDir dir("fuse-far");
  OrbitPlan far_ring = ringOf(3);
  far_ring.radius = 3.4;
  const Scan scan = sugarcaneOrbit(dir.path(), 4, far_ring);
  ReconstructionOptions o;
  o.max_depth = 4.2;
  o.mesh_min_views = 1;  // three views 120 degrees apart see most of it once
  const Reconstruction far = fuseWithPoses(scan, truthOf(scan), o);
  EXPECT_GT(far.mesh.triangles.size(), 1000u);
  EXPECT_GT(far.cloud.size(), 1000u);
}

TEST(Reconstruction, RedwoodFramesComeOutNearTheirGroundTruth) {
  const fs::path data = test::sharedData() / "redwood-livingroom";
  if (!fs::exists(data)) GTEST_SKIP() << "shared data absent";
  const Scan scan = openScan(data);
  ReconstructionOptions o;
  o.max_depth = 3.0;
  o.preprocessing.remove_plane = false;  // a room: the floor is part of the scene
  o.preprocessing.voxel_size = 0.01;
  o.registration.voxel = 0.03;
  o.registration.fine_voxel = 0.01;
  o.registration.quality.inlier_distance = 0.012;  // Redwood's simulated noise: RMSE about 4 mm
  o.tsdf.voxel = 0.01;
  o.tsdf.truncation = 0.04;
  const Reconstruction rec = reconstructScan(scan, o);
  const auto ev = trajectoryError(rec.T_world_cam, truthOf(scan), rec.registered);
  for (bool r : rec.registered) EXPECT_TRUE(r);
  EXPECT_LT(ev.max_rotation_deg, 2.0);
  EXPECT_LT(ev.max_translation_mm, 30.0);
}

TEST(Reconstruction, BadScansAreRefusedWithTheirName) {
  test::TempDir one("fuse-one");
  fs::create_directories(one / "depth");
  writeImageAtomic(one / "depth/000.png", test::planeDepth(kinectV2DepthIntrinsics(), 1.0));
  test::writeBytes(one / "camera_intrinsic.json", R"({"width": 512, "height": 424, "intrinsic_matrix": [366,0,0,0,366,0,256,212,1]})");
  try {
    reconstructScan(openScan(one.path()), ReconstructionOptions{});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at least two frames"), std::string::npos);
  }
  writeImageAtomic(one / "depth/000.png", cv::Mat::zeros(424, 512, CV_16UC1));
  writeImageAtomic(one / "depth/001.png", cv::Mat::zeros(424, 512, CV_16UC1));
  try {
    reconstructScan(openScan(one.path()), ReconstructionOptions{});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no frame has any valid depth"), std::string::npos) << e.what();
  }
}

TEST(Evaluation, TrajectoryErrorIsZeroForARigidlyMovedCopyAndModelErrorSeesAShift) {
  const std::vector<Eigen::Isometry3d> truth{pose(0, 0, 0), pose(0.3, 1, 0), pose(0.6, 1, 1), pose(0.9, 0, 2)};
  std::vector<Eigen::Isometry3d> moved;
  for (const auto& T : truth) moved.push_back(pose(0.4, 3, -2) * T);
  const TrajectoryError e = trajectoryError(moved, truth);
  EXPECT_LT(e.max_rotation_deg, 1e-4);
  EXPECT_LT(e.ate_rmse_mm, 1e-6);
  TriangleMesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.triangles = {{0, 1, 2}, {0, 2, 3}};
  PointCloud on = square.samplePoints(400000, 3), off = on;  // denser than the 2 mm truth samples
  for (auto& p : off.points) p.z() += 0.007f;
  EXPECT_GT(modelError(on, square).scores[0].f, 0.99);
  const ModelError shifted = modelError(off, square);
  EXPECT_LT(shifted.scores[0].f, 0.01) << "7 mm off is outside 5 mm";
  EXPECT_GT(shifted.scores[1].f, 0.99) << "and inside 10 mm";
  EXPECT_NEAR(shifted.chamfer_mm, 7.0, 0.5);
}

TEST(CaptureDiagnosis, PairsWhoseTurnWasFreeGiveNoAngleButAdviceOnTheRoundPot) {
  // Four views, none registered to another: every odometry pair fit a round pot "as well turned"
  // and came out 180° (a bare-floor pepper's did). That is no angle between the views.
  Reconstruction rec;
  rec.registered = {true, false, false, false};
  rec.components = {{0}, {1}, {2}, {3}};
  for (int i = 1; i < 4; ++i) {
    ReconstructionEdge e;
    e.edge.source = i, e.edge.target = i - 1;
    e.edge.T_target_source = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()));
    e.pairwise.verdict = Verdict::Uncertain;
    e.pairwise.doubts = {VerdictReason::NormalsPartlyDisagree, VerdictReason::TurnUnconstrained};
    rec.rejected.push_back(e);
  }
  CaptureDiagnosis d = diagnoseCapture(rec, 2);
  EXPECT_FALSE(d.neighbour_angle_deg);
  ASSERT_FALSE(d.advice.empty());
  EXPECT_NE(d.advice[0].find("3 of 3 neighbouring pairs fit as well turned"), std::string::npos) << d.advice[0];
  // The same pairs with their turn constrained: their 180° is an angle, and too far apart.
  for (auto& e : rec.rejected) e.pairwise.doubts = {VerdictReason::NormalsPartlyDisagree};
  d = diagnoseCapture(rec, 2);
  ASSERT_TRUE(d.neighbour_angle_deg);
  EXPECT_NEAR(*d.neighbour_angle_deg, 180, 1e-6);
  EXPECT_NE(d.advice[0].find("too far to register"), std::string::npos) << d.advice[0];
}

// Neighbouring odometry pairs i -> i - 1 of `turns` (deg about y), each with `verdict` and `doubts`.
Reconstruction ringOfPairs(const std::vector<double>& turns, const std::vector<Verdict>& verdicts,
                           const std::vector<std::vector<VerdictReason>>& doubts) {
  Reconstruction rec;
  rec.registered.assign(turns.size() + 1, false);
  rec.registered[0] = true;
  for (int v = 0; v <= int(turns.size()); ++v) rec.components.push_back({v});
  for (size_t i = 0; i < turns.size(); ++i) {
    ReconstructionEdge e;
    e.edge.source = int(i) + 1, e.edge.target = int(i);
    e.edge.T_target_source = Eigen::Isometry3d(Eigen::AngleAxisd(turns[i] * M_PI / 180, Eigen::Vector3d::UnitY()));
    e.pairwise.verdict = verdicts[i];
    e.pairwise.doubts = doubts[i];
    rec.rejected.push_back(e);
  }
  return rec;
}

TEST(CaptureDiagnosis, OneFailedGuessAmongFreeTurnsIsNoAngleAndRegisteredPairsTellItFirst) {
  // A daylight-greenhouse pepper 30° apart: 10 of 11 neighbouring pairs fit its pot turned
  // freely, the one failed pair's guess is 131°. Taken for the angle, it advised "too far apart".
  const std::vector<VerdictReason> free_turn{VerdictReason::TurnUnconstrained};
  std::vector<double> turns(11, 27.0);
  std::vector<Verdict> verdicts(11, Verdict::Uncertain);
  std::vector<std::vector<VerdictReason>> doubts(11, free_turn);
  turns[5] = 131, verdicts[5] = Verdict::Failed, doubts[5] = {};
  CaptureDiagnosis d = diagnoseCapture(ringOfPairs(turns, verdicts, doubts), 2);
  EXPECT_FALSE(d.neighbour_angle_deg);
  ASSERT_FALSE(d.advice.empty());
  EXPECT_NE(d.advice[0].find("10 of 11 neighbouring pairs fit as well turned"), std::string::npos) << d.advice[0];
  // Four views 90° apart whose pairs all failed: their guesses are the angle there is.
  d = diagnoseCapture(ringOfPairs({90, 88, 200}, std::vector<Verdict>(3, Verdict::Failed), {{}, {}, {}}), 2);
  ASSERT_TRUE(d.neighbour_angle_deg);
  EXPECT_NEAR(*d.neighbour_angle_deg, 90, 1e-6);
  EXPECT_NE(d.advice[0].find("too far to register"), std::string::npos) << d.advice[0];
  // Registered pairs 30° apart beside failed guesses far off: the registered ones tell the angle.
  d = diagnoseCapture(ringOfPairs({30, 150, 160, 31}, {Verdict::Ok, Verdict::Failed, Verdict::Failed, Verdict::Ok}, {{}, {}, {}, {}}), 2);
  ASSERT_TRUE(d.neighbour_angle_deg);
  EXPECT_NEAR(*d.neighbour_angle_deg, 30.5, 1e-6);  // the median of 30 and 31 (with the guesses: 90.5)
}

// The capture benchmark's scan: a daylight greenhouse ring of `views` at 0.85 m, 1.3 m from
// sugarcane plant `seed` (the sensor seeded alike), written into `dir`.
Scan daylightGreenhouseRing(const fs::path& dir, uint64_t seed, int views) {
  const auto plant = generatePlant(plantSpecies("sugarcane"), seed);
  ScanSimulationOptions o;
  o.sensor.setAmbientPreset("daylight");
  o.surroundings = Surroundings::Greenhouse;
  o.seed = seed;
  OrbitPlan p = ringOf(views, 0.85);
  p.radius = 1.3;
  o.orbit = p;
  return simulateScan(plant.model, &plant.traits, o, dir);
}

TEST(Reconstruction, APlantWithNoFloorInViewKeepsItsPointsAndRegisters) {
  // A sugarcane with nothing around it (no floor: a plant before a dark cloth), 12 views in one
  // ring. The largest plane RANSAC finds runs through the plant; taken for a floor, it took
  // everything behind it (up to 90 % of a view's points) and 3 of 12 views registered.
  test::TempDir dir("fuse-nofloor");
  const auto plant = generatePlant(plantSpecies("sugarcane"), 2);
  ScanSimulationOptions o;
  o.surroundings = Surroundings::None;
  o.seed = 2;
  o.orbit = ringOf(12, 0.85);
  const Scan scan = simulateScan(plant.model, &plant.traits, o, dir.path() / "scan");
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{});
  const TrajectoryError ev = trajectoryError(rec.T_world_cam, truthOf(scan), rec.registered);
  EXPECT_EQ(std::count(rec.registered.begin(), rec.registered.end(), true), 12);
  EXPECT_LT(ev.max_rotation_deg, 0.5);
  EXPECT_LT(ev.max_translation_mm, 3.0);
}

TEST(Reconstruction, AFourViewRingRegistersAllSixPairsAndClosesItsTriangles) {
  // The capture benchmark's daylight greenhouse ring of 4 views, sugarcane 2: its chain of three
  // pairs alone left three views 0.61 degrees / 10.1 mm off (no triangle to check, no second
  // path to average); with the diagonals and the ring's closure, 0.34 degrees / 5.4 mm (on the
  // smoothed depth, bench capture: 0.15 degrees / 4.2 mm).
  test::TempDir dir("fuse-ring4");
  const Scan scan = daylightGreenhouseRing(dir.path() / "scan", 2, 4);
  const Reconstruction rec = reconstructScan(scan, ReconstructionOptions{});
  EXPECT_EQ(rec.edges.size() + rec.rejected.size(), 6u) << "every pair of the four views tried";
  EXPECT_EQ(rec.cycle_check.triangles, 4);
  std::vector<Eigen::Isometry3d> truth;
  for (const auto& f : scan.frames) truth.push_back(*f.T_world_cam_truth);
  const TrajectoryError ev = trajectoryError(rec.T_world_cam, truth, rec.registered);
  EXPECT_EQ(std::count(rec.registered.begin(), rec.registered.end(), true), 4);
  EXPECT_LT(ev.max_rotation_deg, 0.5);
  EXPECT_LT(ev.max_translation_mm, 7.5);
}

TEST(Reconstruction, ViewsFarApartAroundAPlantRegisterByATurnAboutItsAxis) {
  // Four views of a daylight greenhouse sugarcane (the capture benchmark's ring): views 90 and
  // 180 degrees apart share few matching features; the plant's axis, found in each view, and
  // the floor's up leave one unknown, the turn, which the sweep searches. Measured: here the
  // 180-degree pair 2 -> 0 is 172.5 degrees off without the sweep (with it 1.06 degrees / 17 mm
  // on raw depth, 0.98 degrees / 8.9 mm on the smoothed depth; the 90-degree pair 1 -> 0 0.16
  // degrees / 3.3 mm); on the benchmark's 12-view rings,
  // sugarcane and maize pairs 90 degrees apart 167-179 degrees off without it.
  test::TempDir dir("fuse-wide");
  const Scan scan = daylightGreenhouseRing(dir.path() / "scan", 1, 4);
  const ReconstructionOptions ro;
  Reconstruction scratch;
  const detail::PreparedScan ps = detail::prepareViews(scan, ro, scratch);
  for (auto [src, tgt] : {std::pair{1, 0}, std::pair{2, 0}, std::pair{3, 1}}) {
    const auto& s = ps.views[size_t(src)];
    const auto& t = ps.views[size_t(tgt)];
    ASSERT_TRUE(s.axis_point && t.axis_point) << src << " -> " << tgt;
    const RegistrationInputs in = detail::pairInputs(scan, s, t);
    const RegistrationResult r = registerPair(detail::registrationCloud(s), detail::registrationCloud(t), ro.registration, in);
    const PoseError e = poseError(r.T_target_source, scan.frames[size_t(tgt)].T_world_cam_truth->inverse() *
                                                         *scan.frames[size_t(src)].T_world_cam_truth);
    const bool opposite = src - tgt == 2;  // 180 degrees: the right basin, less precise (few shared surfaces)
    EXPECT_LT(e.rotation_deg, opposite ? 2.0 : 1.0) << src << " -> " << tgt << ": " << r.reason;
    EXPECT_LT(e.translation_mm, opposite ? 30.0 : 10.0) << src << " -> " << tgt;
    EXPECT_NE(r.verdict, Verdict::Failed) << src << " -> " << tgt << ": " << r.reason;
  }
}

TEST(Reconstruction, SmoothedDepthKeepsTheFineFitNearTheTruthAtThreeTimesDaylightNoise) {
  // A daylight greenhouse ring of sugarcane 1 at three times the preset's axial noise (about
  // 9 mm measured, the independent greenhouse-like scans' 6-9 mm): the fine fit started at the
  // true pose of 30-degree neighbours ends far from it on the raw depth (the leaves' edges in a
  // thick noise slab), near it on depth smoothed by 2.5 times each frame's measured noise.
  // Measured here: median 4.9 mm raw, 2.8 mm smoothed (bench noise, 3 species: 6.8 / 3.0 mm).
  test::TempDir dir("fuse-noisy");
  const auto plant = generatePlant(plantSpecies("sugarcane"), 1);
  ScanSimulationOptions so;
  so.sensor.setAmbientPreset("daylight");
  so.sensor.noise_scale = 3;
  so.surroundings = Surroundings::Greenhouse;
  OrbitPlan p = ringOf(12, 0.85);
  p.radius = 1.3;
  so.orbit = p;
  const Scan scan = simulateScan(plant.model, &plant.traits, so, dir.path() / "scan");
  auto medianErrorFromTheTruth = [&](double smoothing_in_sigmas) {
    ReconstructionOptions ro;
    ro.preprocessing.depth_smoothing_in_sigmas = smoothing_in_sigmas;
    Reconstruction scratch;
    const detail::PreparedScan ps = detail::prepareViews(scan, ro, scratch);
    std::vector<double> mm;
    for (int i = 1; i < 12; i += 2) {
      const auto &s = ps.views[size_t(i)], &t = ps.views[size_t(i - 1)];
      EXPECT_TRUE(s.noise && *s.noise > 0.006 && *s.noise < 0.012) << "view " << i << " noise " << s.noise.value_or(-1);
      RegistrationInputs in = detail::pairInputs(scan, s, t);
      const Eigen::Isometry3d truth =
          scan.frames[size_t(i - 1)].T_world_cam_truth->inverse() * *scan.frames[size_t(i)].T_world_cam_truth;
      in.initial_guess = truth;
      const RegistrationResult r = registerPair(detail::registrationCloud(s), detail::registrationCloud(t), ro.registration, in);
      mm.push_back(poseError(r.T_target_source, truth).translation_mm);
    }
    std::sort(mm.begin(), mm.end());
    return mm[mm.size() / 2];
  };
  const double raw = medianErrorFromTheTruth(0);
  const double smoothed = medianErrorFromTheTruth(ReconstructionOptions{}.preprocessing.depth_smoothing_in_sigmas);
  EXPECT_LT(smoothed, 4.0) << "raw " << raw;
  EXPECT_LT(smoothed, 0.7 * raw) << "raw " << raw;
}
