// register/: pairwise registration recovers known transforms and says when it failed.
#include <gtest/gtest.h>
#include <omp.h>

#include <fstream>
#include <random>

#include "capture/ply_io.hpp"
#include "capture/trajectory.hpp"
#include "capture/view_preprocessing.hpp"
#include "eval/pose_error.hpp"
#include "capture/preprocess.hpp"
#include "register/alignment_quality.hpp"
#include "register/fpfh_matching.hpp"
#include "register/point_to_plane_icp.hpp"
#include "register/registration.hpp"
#include "register/robust_pose.hpp"
#include "register/turn_constraint.hpp"
#include "register/voxel_hash_map.hpp"
#include "sim/plant_generator.hpp"
#include "sim/ray_scene.hpp"
#include "sim/scan_simulation.hpp"
#include "sim/surroundings.hpp"
#include "sim/tof_sensor.hpp"
#include "sim/view_planner.hpp"
#include "test_support.hpp"

using namespace plantrec;

namespace {

struct SimView {
  PointCloud cloud;
  cv::Mat depth;
  Eigen::Isometry3d T_world_cam;
  std::optional<Eigen::Vector3d> up;
};

// A sugarcane on the floor seen by the simulated Kinect from azimuth `deg` (orbit, 1.4 m).
class SimulatedPlant {
 public:
  explicit SimulatedPlant(uint64_t seed, const std::string& species = "sugarcane")
      : plant_(generatePlant(plantSpecies(species), seed)), sensor_(TofSensorModel{}),
        meta_(simulatedScanMetadata(sensor_.model(), true)) {
    scene_.add(plant_.model, SceneMount::Fixed);
    scene_.add(makeSurroundings(Surroundings::Floor, plant_.model.mesh.bounds().min().z(), 1), SceneMount::Fixed);
    scene_.commit();
  }
  SimView view(double deg, uint64_t seed = 1) const {
    const double a = deg * M_PI / 180;
    SimView v;
    v.T_world_cam = lookAt({1.4 * std::cos(a), 1.4 * std::sin(a), 0.8}, {0, 0, 0.45});
    Frame f;
    f.depth = sensor_.render(scene_, v.T_world_cam, seed, uint64_t(deg * 10)).depth;
    v.depth = f.depth;
    ViewPreprocessingOptions p;
    p.max_depth = 2.2;
    p.remove_plane = true;
    ViewPreprocessingReport report;
    v.cloud = preprocessView(f, meta_, p, &report);
    if (report.up) v.up = report.up->cast<double>();
    return v;
  }
  RegistrationInputs inputs(const SimView& src, const SimView& tgt) const {
    RegistrationInputs in;
    in.target_view = TargetView{meta_.depth_intrinsics, tgt.depth, 1000.0};
    in.source_up = src.up;
    in.target_up = tgt.up;
    return in;
  }

 private:
  GeneratedPlant plant_;
  RayScene scene_;
  TofSensor sensor_;
  Scan meta_;
};

Eigen::Isometry3d truthOf(const SimView& src, const SimView& tgt) { return tgt.T_world_cam.inverse() * src.T_world_cam; }

PointCloud box(int n, Eigen::Vector3f size, uint64_t seed) {
  PointCloud c;
  std::mt19937 rng{static_cast<unsigned>(seed)};
  std::uniform_real_distribution<float> u(0.f, 1.f);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3f p(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z());
    const int face = i % 3;
    p[face] = (i / 3) % 2 ? size[face] : 0.f;  // on the surface
    c.points.push_back(p);
  }
  return c;
}

}  // namespace

TEST(GncIcp, RecoversTheRelativePoseOfSimulatedSugarcaneViewsUpTo60DegreesApart) {
  const SimulatedPlant plant(11);
  const SimView target = plant.view(0);
  for (double sep : {15.0, 30.0, 45.0, 60.0}) {
    const SimView source = plant.view(sep);
    const RegistrationResult r = registerPair(source.cloud, target.cloud, {}, plant.inputs(source, target));
    const PoseError e = poseError(r.T_target_source, truthOf(source, target));
    EXPECT_LT(e.rotation_deg, 0.5) << sep << " deg apart";
    EXPECT_LT(e.translation_mm, 5.0) << sep << " deg apart";
    EXPECT_EQ(r.verdict, Verdict::Ok) << sep << " deg apart: " << r.reason;
    EXPECT_GT(r.inlier_ratio, 0.6);
    EXPECT_GT(r.information.trace(), 0);
  }
}

TEST(GncIcp, TurntablePairsRegisterAboutTheAxisFoundInTheStaticPot) {
  // A fixed camera before a turntable with clutter around: the static background (learnt from
  // the scan's frames) goes, the axis comes from the static pot, a sweep about it seeds the search.
  test::TempDir dir("register-turntable");
  const auto plant = generatePlant(plantSpecies("sugarcane"), 13);
  ScanSimulationOptions so;
  TurntablePlan t;
  t.steps = 12;  // 30° steps
  so.turntable = t;
  so.surroundings = Surroundings::Clutter;
  simulateScan(plant.model, &plant.traits, so, dir.path());
  const Scan scan = openScan(dir.path());
  std::vector<Frame> frames;
  for (size_t i = 0; i < scan.frames.size(); ++i) frames.push_back(loadFrame(scan, i));
  ViewPreprocessingOptions p;
  p.max_depth = 2.0;
  p.remove_plane = true;
  const FixedCameraViews fixed = preprocessFixedCameraViews(frames, scan, p);
  ASSERT_TRUE(fixed.axis);
  // The truth: the plant frame's z axis through its origin, in the camera's frame.
  const Eigen::Isometry3d T_cam_plant = scan.frames[0].T_world_cam_truth->inverse();
  const Eigen::Vector3d d = fixed.axis->point - T_cam_plant.translation(), n = T_cam_plant.linear().col(2);
  EXPECT_LT((d - d.dot(n) * n).norm(), 0.01) << "axis off the truth by " << (d - d.dot(n) * n).transpose();
  EXPECT_GT(fixed.axis->direction.dot(n), std::cos(2 * M_PI / 180));
  for (size_t j : {1, 2}) {
    RegistrationInputs in;
    in.target_view = TargetView{scan.depth_intrinsics, frames[0].depth, scan.depth_scale};
    in.source_up = fixed.views[j].up->cast<double>();
    in.target_up = fixed.views[0].up->cast<double>();
    in.turntable_axis = fixed.axis;
    const RegistrationResult r = registerPair(fixed.views[j].cloud, fixed.views[0].cloud, {}, in);
    const PoseError e = poseError(r.T_target_source, scan.frames[0].T_world_cam_truth->inverse() * *scan.frames[j].T_world_cam_truth);
    EXPECT_LT(e.rotation_deg, 1.0) << 30 * j << " deg apart";
    EXPECT_LT(e.translation_mm, 10.0) << 30 * j << " deg apart";
    EXPECT_EQ(r.verdict, Verdict::Ok) << r.reason;
  }
}

TEST(Registration, AWrongAlignmentIsFlagged) {
  // Plain ICP from the identity cannot bridge 120 degrees; whatever it converges to, the figures
  // must not call it ok.
  const SimulatedPlant plant(12);
  const SimView target = plant.view(0), source = plant.view(120);
  RegistrationOptions o;
  o.method = RegistrationMethod::Icp;
  const RegistrationResult r = registerPair(source.cloud, target.cloud, o, plant.inputs(source, target));
  const PoseError e = poseError(r.T_target_source, truthOf(source, target));
  ASSERT_FALSE(e.within(kSuccessRotationDeg, kSuccessTranslationMm)) << "the test needs a failed alignment";
  EXPECT_NE(r.verdict, Verdict::Ok) << "a wrong alignment was called ok";
}

// One camera saw a bench within range that the other did not: at the right pose the overlap is
// the whole of the other view, however small a share of the first it is.
TEST(AlignmentQuality, AViewThatSawMoreOverlapsTheOtherByAllOfTheOthersCloud) {
  const PointCloud plant = test::boxSurface({0.05f, 0.05f, 0.15f}, 0.004f, {0, 0, 1.0f});
  PointCloud more = plant;
  for (const auto& p : test::boxSurface({0.4f, 0.02f, 0.4f}, 0.004f, {0.7f, 0, 1.6f}).points) more.points.push_back(p);
  ASSERT_GT(more.size(), 8 * plant.size()) << "the plant must be a small share of the wider view";
  for (const bool wider_is_source : {true, false}) {
    RegistrationResult r;
    assessAlignment(wider_is_source ? more : plant, wider_is_source ? plant : more, QualityOptions{}, r);
    EXPECT_GT(r.overlap, 0.9) << (wider_is_source ? "source" : "target") << " saw more";
    EXPECT_EQ(r.verdict, Verdict::Ok) << r.reason;
  }
  // Moved off the plant, neither share is large.
  RegistrationResult off;
  off.T_target_source.translation() = Eigen::Vector3d(0.25, 0, 0);
  assessAlignment(more, plant, QualityOptions{}, off);
  EXPECT_LT(off.overlap, QualityOptions{}.ok_overlap);
}

// A wall read 1.00 m away, points 2.5 cm before it: free with no offset (the margin is 3 cm),
// seen through once the camera's range offset says the wall really stands 2 cm farther.
TEST(FreeSpaceTest, TheTargetsDepthIsReadWithItsRangeOffset) {
  CameraIntrinsics K;
  K.width = 64, K.height = 48, K.fx = K.fy = 60, K.cx = 31.5, K.cy = 23.5;
  const cv::Mat wall = test::planeDepth(K, 1.0);
  std::vector<Eigen::Vector3f> before_wall;
  for (float x = -0.2f; x <= 0.2f; x += 0.02f) before_wall.emplace_back(x, 0.05f, 0.975f);
  const TargetView plain{K, wall, 1000.0};
  EXPECT_DOUBLE_EQ(FreeSpaceTest(plain, 0.03).violation(before_wall), 0.0);
  const TargetView offset{K, wall, 1000.0, 0.02};
  EXPECT_DOUBLE_EQ(FreeSpaceTest(offset, 0.03).violation(before_wall), 1.0);
}

// A strip of leaf 0.5 m before a wall read 1.00 m away: the camera saw through it wherever it
// faces the camera, but a strip turned edge-on (incidence beyond kEdgeOnIncidenceDeg) is one a
// time-of-flight pixel cannot measure, so its points say nothing; just inside the limit they count.
TEST(FreeSpaceTest, ASurfaceTheTargetSeesEdgeOnSaysNothing) {
  CameraIntrinsics K;
  K.width = 64, K.height = 48, K.fx = K.fy = 60, K.cx = 31.5, K.cy = 23.5;
  const TargetView wall{K, test::planeDepth(K, 1.0), 1000.0};
  const FreeSpaceTest test(wall, 0.03);
  std::vector<Eigen::Vector3f> strip;
  for (float x = -0.1f; x <= 0.1f; x += 0.01f) strip.emplace_back(x, 0.0f, 0.5f);
  auto normalsAt = [&](double incidence_deg) {  // turned about the y axis away from each point's ray
    std::vector<Eigen::Vector3f> n;
    for (const auto& p : strip) {
      const Eigen::Vector3f ray = p.normalized();
      n.push_back(Eigen::AngleAxisf(float(incidence_deg * M_PI / 180), Eigen::Vector3f::UnitY()) * -ray);
    }
    return n;
  };
  EXPECT_DOUBLE_EQ(test.violation(strip), 1.0);
  EXPECT_DOUBLE_EQ(test.violation(strip, normalsAt(0)), 1.0);
  EXPECT_DOUBLE_EQ(test.violation(strip, normalsAt(kEdgeOnIncidenceDeg - 3)), 1.0);
  EXPECT_DOUBLE_EQ(test.violation(strip, normalsAt(kEdgeOnIncidenceDeg + 3)), -1.0);  // none says anything
  EXPECT_DOUBLE_EQ(test.violation(strip, normalsAt(180 - kEdgeOnIncidenceDeg - 3)), -1.0);  // its back, edge-on
}

TEST(TurnConstraint, APotFitsTurnedAndIsFlaggedWhileAPlantWithLeavesIsNot) {
  // A pot seen from the side (a cylinder about the vertical, y down) against itself: a turn
  // about its axis keeps every inlier, so the alignment says nothing of the turn.
  PointCloud pot;
  for (int i = 0; i < 360; ++i)
    for (int k = 0; k < 40; ++k) {
      const double a = M_PI * i / 360.0;  // the camera's half
      pot.points.emplace_back(float(0.1 * std::cos(a)), float(0.1 - 0.005 * k), float(1.0 - 0.1 * std::sin(a)));
    }
  const Eigen::Vector3d up(0, -1, 0);
  const auto pot_sharpness = turnSharpness(pot, pot, Eigen::Isometry3d::Identity(), up, QualityOptions{});  // 6 mm, 10°
  ASSERT_TRUE(pot_sharpness.has_value());
  EXPECT_LT(*pot_sharpness, 0.1);
  RegistrationResult r;
  r.verdict = Verdict::Ok;
  checkTurnConstraint(pot, pot, up, std::nullopt, QualityOptions{}, r);
  EXPECT_EQ(r.verdict, Verdict::Uncertain);
  EXPECT_EQ(r.cause, VerdictReason::TurnUnconstrained);
  // A sugarcane pair 30 degrees apart registers with its turn well fixed.
  const SimulatedPlant plant(11);
  const SimView target = plant.view(0), source = plant.view(30);
  const RegistrationResult p = registerPair(source.cloud, target.cloud, {}, plant.inputs(source, target));
  ASSERT_TRUE(p.turn_sharpness.has_value());
  EXPECT_GT(*p.turn_sharpness, QualityOptions{}.min_turn_sharpness);
  EXPECT_EQ(p.verdict, Verdict::Ok) << p.reason;
  // Without an up direction the check is not made.
  RegistrationInputs no_up = plant.inputs(source, target);
  no_up.target_up.reset();
  EXPECT_FALSE(registerPair(source.cloud, target.cloud, {}, no_up).turn_sharpness.has_value());
}

TEST(TurnConstraint, TheTurnIsProbedAboutThePlantsAxisWhereItIsKnown) {
  // A pot seen from the side (axis x = 0, z = 1, y down) beside a larger flat, level plate 35 cm
  // to its right (a bench top): the cloud's median lies on the plate, far from the pot. About
  // the pot's axis the pair turns freely (the pot is round, the plate slides in its own plane);
  // about any vertical near the plate the pot swings away and the turn looks fixed.
  PointCloud cloud;
  for (int i = 0; i < 360; ++i)
    for (int k = 0; k < 20; ++k) {
      const double a = M_PI * i / 360.0;
      cloud.points.emplace_back(float(0.1 * std::cos(a)), float(0.1 - 0.01 * k), float(1.0 - 0.1 * std::sin(a)));
    }
  for (int i = 0; i < 120; ++i)
    for (int k = 0; k < 120; ++k) cloud.points.emplace_back(float(0.2 + 0.005 * i), 0.1f, float(0.7 + 0.005 * k));
  const Eigen::Vector3d up(0, -1, 0), pot_axis(0, 0, 1);
  const QualityOptions o;
  const auto about_median = turnSharpness(cloud, cloud, Eigen::Isometry3d::Identity(), up, o);
  const auto about_pot = turnSharpness(cloud, cloud, Eigen::Isometry3d::Identity(), up, o, pot_axis);
  ASSERT_TRUE(about_median && about_pot);
  EXPECT_GT(*about_median, o.min_turn_sharpness) << "the test needs a median off the pot's axis";
  EXPECT_LT(*about_pot, o.min_turn_sharpness);
  RegistrationResult r;
  r.verdict = Verdict::Ok;
  checkTurnConstraint(cloud, cloud, up, pot_axis, o, r);
  EXPECT_EQ(r.cause, VerdictReason::TurnUnconstrained);
}

TEST(Registration, PlainIcpRecoversASmallMotion) {
  const SimulatedPlant plant(13);
  const SimView target = plant.view(0), source = plant.view(3);
  RegistrationOptions o;
  o.method = RegistrationMethod::Icp;
  const RegistrationResult r = registerPair(source.cloud, target.cloud, o, plant.inputs(source, target));
  EXPECT_LT(poseError(r.T_target_source, truthOf(source, target)).rotation_deg, 1.0);
  EXPECT_FALSE(r.times.empty());
}

TEST(Registration, ThePaperMethodRunsItsFourStagesAndItsVerdictMatchesItsError) {
  // NARF keypoints, FPFH at them, SAC-IA, ICP: on thin simulated leaves it often fails (see the
  // benchmark); what must hold is that it runs its stages and does not call a wrong result ok.
  const SimulatedPlant plant(13);
  const SimView target = plant.view(0), source = plant.view(10);
  RegistrationOptions o;
  o.method = RegistrationMethod::Paper;
  const RegistrationResult r = registerPair(source.cloud, target.cloud, o, plant.inputs(source, target));
  ASSERT_GE(r.times.size(), 4u) << r.reason;
  EXPECT_EQ(r.times[0].stage, "narf keypoints");
  EXPECT_EQ(r.times[2].stage, "sac-ia");
  EXPECT_TRUE(r.T_target_source.matrix().allFinite());
  const PoseError e = poseError(r.T_target_source, truthOf(source, target));
  // With parameters that follow the clouds (PCL's tutorials' values failed here, 151° off on the
  // bench's Table 2 pair): measured 0.89° / 13 mm, verdict ok.
  EXPECT_TRUE(e.within(kSuccessRotationDeg, kSuccessTranslationMm)) << e.rotation_deg << " deg, " << e.translation_mm << " mm";
  if (!e.within(kSuccessRotationDeg, kSuccessTranslationMm)) {
    EXPECT_NE(r.verdict, Verdict::Ok);
  }
}

namespace {
// The real bunny pair of ../shared/data (Stanford scans 45° apart) with its true transform; empty
// where the data set is absent.
struct BunnyPair {
  PointCloud source, target;
  Eigen::Isometry3d truth;
};
std::optional<BunnyPair> bunnyPair() {
  const auto dir = test::sharedData() / "bunny";
  if (!std::filesystem::exists(dir / "bun000.ply")) return std::nullopt;
  BunnyPair b{readPlyCloud(dir / "bun045.ply"), readPlyCloud(dir / "bun000.ply"), {}};
  std::ifstream in(dir / "T_bun000_from_bun045.txt");
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) in >> M(i / 4, i % 4);
  b.truth = rigidFromMatrix(M, "bunny");
  return b;
}
}  // namespace

TEST(Registration, ThePaperMethodRegistersTheRealBunnyPairWithin2DegreesAnd5Millimetres) {
  const auto bunny = bunnyPair();
  if (!bunny) GTEST_SKIP() << "../shared/data/bunny is absent";
  const PointCloud &source = bunny->source, &target = bunny->target;
  RegistrationOptions o;
  o.method = RegistrationMethod::Paper;
  o.fine_voxel = 0.0015;  // the assessment's grid: the bunny is 15 cm tall
  o.quality.inlier_distance = 0.003;
  const RegistrationResult r = registerPair(source, target, o);
  const PoseError e = poseError(r.T_target_source, bunny->truth);
  EXPECT_LT(e.rotation_deg, 2.0);  // measured 1.79° / 1.3 mm (tutorial values: 160° off)
  EXPECT_LT(e.translation_mm, 5.0);
}

TEST(GncIcp, AGoodInitialGuessIsUsed) {
  const SimulatedPlant plant(14);
  const SimView target = plant.view(0), source = plant.view(80);
  RegistrationInputs in = plant.inputs(source, target);
  Eigen::Isometry3d guess = truthOf(source, target);
  guess.translation() += Eigen::Vector3d(0.02, -0.01, 0.015);
  guess.linear() = guess.linear() * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
  in.initial_guess = guess;
  const RegistrationResult r = registerPair(source.cloud, target.cloud, {}, in);
  const PoseError e = poseError(r.T_target_source, truthOf(source, target));
  // 80 degrees apart the views share little: the guess brings it within a degree and 2 cm —
  // refined from the guess, not from a hypothesis of the global search.
  EXPECT_LT(e.rotation_deg, 1.0);
  EXPECT_LT(e.translation_mm, 20.0);
  ASSERT_TRUE(r.hypothesis.has_value());
  EXPECT_EQ(*r.hypothesis, HypothesisSource::InitialGuess) << hypothesisSourceName(*r.hypothesis);
}

TEST(GncIcp, AWrongInitialGuessLosesToTheGlobalSearch) {
  // 30° apart, a guess 60° the wrong way about the vertical: the search's hypotheses win.
  const SimulatedPlant plant(14);
  const SimView target = plant.view(0), source = plant.view(30);
  RegistrationInputs in = plant.inputs(source, target);
  in.initial_guess = truthOf(source, target) * Eigen::Isometry3d(Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitY()));
  const RegistrationResult r = registerPair(source.cloud, target.cloud, {}, in);
  EXPECT_TRUE(poseError(r.T_target_source, truthOf(source, target)).within(kSuccessRotationDeg, kSuccessTranslationMm));
  ASSERT_TRUE(r.hypothesis.has_value());
  EXPECT_NE(*r.hypothesis, HypothesisSource::InitialGuess);
}

TEST(GncIcp, TheRealBunnyPairIsWithin1DegreeAnd5Millimetres) {
  const auto bunny = bunnyPair();
  if (!bunny) GTEST_SKIP() << "../shared/data/bunny is absent";
  const PointCloud &source = bunny->source, &target = bunny->target;
  RegistrationOptions o;
  o.voxel = 0.004;
  o.fine_voxel = 0.0015;
  o.quality.inlier_distance = 0.003;
  const RegistrationResult r = registerPair(source, target, o);
  const PoseError e = poseError(r.T_target_source, bunny->truth);
  EXPECT_LT(e.rotation_deg, 1.0);
  EXPECT_LT(e.translation_mm, 5.0);
  EXPECT_EQ(r.verdict, Verdict::Ok) << r.reason;
}

TEST(Registration, HopelessInputsFailWithoutThrowingOrHanging) {
  const PointCloud cube = box(4000, {0.3f, 0.2f, 0.25f}, 1);
  PointCloud far_cube = cube;
  Eigen::Isometry3d away = Eigen::Isometry3d::Identity();
  away.translation() = Eigen::Vector3d(5, 0, 0);
  far_cube.transform(away);
  PointCloud plane;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 60; ++j) plane.points.emplace_back(0.01f * float(i), 0.01f * float(j), 1.0f);
  PointCloud line;
  for (int i = 0; i < 3000; ++i) line.points.emplace_back(0.0005f * float(i), 0.f, 1.f);
  const SimulatedPlant plant(15);
  const PointCloud leaves = plant.view(0).cloud;
  struct Case {
    const char* name;
    const PointCloud *source, *target;
  } cases[] = {{"no overlap", &leaves, &far_cube}, {"plant vs plane", &leaves, &plane}, {"collinear", &line, &line},
               {"empty", &leaves, nullptr}};
  const PointCloud empty;
  for (const auto& c : cases)
    for (auto m : {RegistrationMethod::GncIcp, RegistrationMethod::Icp}) {
      RegistrationOptions o;
      o.method = m;
      RegistrationResult r;
      ASSERT_NO_THROW(r = registerPair(*c.source, c.target ? *c.target : empty, o)) << c.name;
      EXPECT_EQ(r.verdict, Verdict::Failed) << c.name << " with " << registrationMethodName(m);
      EXPECT_FALSE(r.reason.empty()) << c.name;
    }
}

TEST(GncIcp, SameSeedSameTransformWithOneAndTwoThreads) {
  const SimulatedPlant plant(16);
  const SimView target = plant.view(0), source = plant.view(35);
  const RegistrationInputs in = plant.inputs(source, target);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const RegistrationResult a = registerPair(source.cloud, target.cloud, {}, in);
  omp_set_num_threads(2);
  const RegistrationResult b = registerPair(source.cloud, target.cloud, {}, in);
  omp_set_num_threads(saved);
  EXPECT_TRUE(a.T_target_source.matrix() == b.T_target_source.matrix()) << "not bit-identical";
}

TEST(RobustPose, GncTlsAndGravityAlignedRansacSurviveHeavyOutliers) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.2, -0.1, 0.05);
  std::vector<PointPair> pairs;
  for (int i = 0; i < 400; ++i) {
    const Eigen::Vector3d s(u(rng), u(rng), u(rng));
    pairs.push_back({s, i % 10 < 3 ? Eigen::Vector3d(T * s) : Eigen::Vector3d(u(rng), u(rng), u(rng))});  // 70 % outliers
  }
  const RobustPose gnc = gncTruncatedLeastSquares(pairs, 0.01);
  EXPECT_LT(poseError(gnc.T_target_source, T).rotation_deg, 0.1);
  const auto hyps = gravityAlignedRansac(pairs, Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitZ(), 0.01, 1);
  ASSERT_FALSE(hyps.empty());
  EXPECT_LT(poseError(hyps.front(), T).translation_mm, 1.0);
}

// The faces of a 30 x 20 x 10 cm box on a 4 mm grid, with normals, in front of a camera.
PointCloud boxSurface() { return test::boxSurface({0.15f, 0.10f, 0.05f}, 0.004f, {0.3f, 0.1f, 1.2f}); }

// A target prepared once (its map built for several fits) gives each fit the answer it gets alone,
// with and without the neighbour index; a target prepared for another radius is refused.
TEST(PointToPlaneIcp, APreparedTargetGivesTheSameFitsAsTheCloud) {
  const PointCloud target = boxSurface();
  PointCloud source = target;
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.linear() = Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  off.translation() = Eigen::Vector3d(0.006, -0.004, 0.003);
  source.transform(off);
  const IcpScale scale{0.004, 0.012, 30};
  for (size_t fits : {size_t(1), size_t(0)}) {  // fits 0: no query expected, no index
    const IcpTarget prepared(target, scale, source.size(), fits);
    for (int k = 0; k < 3; ++k) {
      Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
      start.translation() = Eigen::Vector3d(0.002 * k, 0, -0.001 * k);
      const IcpOutcome alone = pointToPlaneScale(source, target, start, scale);
      const IcpOutcome shared = pointToPlaneScale(source, prepared, start, scale);
      EXPECT_EQ(alone.iterations, shared.iterations);
      EXPECT_TRUE(alone.T_target_source.matrix() == shared.T_target_source.matrix()) << "start " << k << ", fits " << fits;
    }
  }
  EXPECT_LT(poseError(pointToPlaneScale(source, target, Eigen::Isometry3d::Identity(), scale).T_target_source, off.inverse()).translation_mm, 0.1);
  const IcpTarget other(target, IcpScale{0.004, 0.02, 30}, source.size());
  EXPECT_THROW(pointToPlaneScale(source, other, Eigen::Isometry3d::Identity(), scale), std::invalid_argument);
}

// Multiview refinement's one map of every view in the world: a view's fit onto the others is
// the fit onto a model of them moved into its frame, up to the rounding of moving them twice.
TEST(PointToPlaneIcp, AViewsFitOntoTheOthersInTheWorldIsItsFitOntoTheirModel) {
  const PointCloud box = boxSurface();
  std::vector<Eigen::Isometry3d> T_world(4, Eigen::Isometry3d::Identity());
  std::vector<PointCloud> views(4, box);
  for (size_t j = 0; j < 4; ++j) {  // each view the box seen from its own camera pose, view 1 slightly off
    T_world[j].linear() = Eigen::AngleAxisd(0.4 * double(j), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_world[j].translation() = Eigen::Vector3d(0.3 * double(j), -0.1, 0.05 * double(j));
    views[j].transform(T_world[j].inverse());
  }
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.linear() = Eigen::AngleAxisd(0.004, Eigen::Vector3d(1, -2, 1).normalized()).toRotationMatrix();
  off.translation() = Eigen::Vector3d(0.002, 0.001, -0.001);
  const Eigen::Isometry3d T1 = T_world[1] * off;  // view 1 believed here
  std::vector<Eigen::Isometry3d> believed = T_world;
  believed[1] = T1;
  const std::vector<uint8_t> others{1, 0, 0, 1};  // view 1 onto views 0 and 3 (2 left out)
  PointCloud model;  // what the refinement built before: views 0 and 3 in view 1's frame
  for (size_t j : {size_t(0), size_t(3)}) {
    PointCloud v = views[j];
    v.transform(T1.inverse() * believed[j]);
    model.points.insert(model.points.end(), v.points.begin(), v.points.end());
    model.normals.insert(model.normals.end(), v.normals.begin(), v.normals.end());
  }
  const IcpScale scale{0.004, 0.012, 30};
  std::vector<const PointCloud*> placed;
  for (const auto& v : views) placed.push_back(&v);
  const ViewsInWorld world(placed, believed, {true, true, true, true}, scale, box.size(), 4);
  const IcpOutcome in_world = pointToPlaneOntoViews(views[1], T1, world, others, Eigen::Isometry3d::Identity(), scale);
  const IcpOutcome onto_model = pointToPlaneScale(views[1], model, Eigen::Isometry3d::Identity(), scale);
  const PoseError between = poseError(in_world.T_target_source, onto_model.T_target_source);
  EXPECT_LT(between.rotation_deg, 1e-4);
  EXPECT_LT(between.translation_mm, 1e-3);
  EXPECT_LT(poseError(T1 * in_world.T_target_source, T_world[1]).translation_mm, 0.1);  // and it is the right one
  EXPECT_EQ(world.pointsOf(others), 2 * box.size());
  EXPECT_THROW(pointToPlaneOntoViews(views[1], T1, world, {1, 0}, Eigen::Isometry3d::Identity(), scale), std::invalid_argument);
}

TEST(PointToPlaneIcp, ATurnAboutAKnownAxisIsRecoveredFromTwoDegreesOff) {
  TurntableAxis axis;
  axis.point = {0.25, 0.3, 1.25};
  axis.direction = Eigen::Vector3d(0.05, -1, 0.1).normalized();
  const PointCloud target = boxSurface();
  PointCloud source = target;
  const double theta = 0.4;
  source.transform(axis.turn(theta).inverse());  // so that T_target_source = turn(θ)
  double found = 0;
  const IcpOutcome out = pointToPlaneAboutAxis(source, target, axis.point, axis.direction, theta + 2 * M_PI / 180,
                                               IcpScale{0.004, 0.03, 30}, &found);
  EXPECT_NEAR(found, theta, 1e-4);
  EXPECT_LT(poseError(out.T_target_source, axis.turn(theta)).translation_mm, 0.1);
}

TEST(PointToPlaneIcp, TheRobustCostIsLowestAtTheTruePose) {
  const PointCloud target = boxSurface();
  const IcpScale scale{0.004, 0.012, 30};
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation() = Eigen::Vector3d(0.001, -0.001, 0.001);
  EXPECT_LT(pointToPlaneCost(target, target, Eigen::Isometry3d::Identity(), scale), 1e-6);
  EXPECT_GT(pointToPlaneCost(target, target, off, scale), 0.01);
  EXPECT_EQ(pointToPlaneCost(PointCloud{}, target, off, scale), 1.0);
}

TEST(VoxelHashMap, FindsTheNearestPointWithinTheRadiusOnly) {
  std::vector<Eigen::Vector3f> pts{{0, 0, 0}, {0.05f, 0, 0}, {0.5f, 0.5f, 0.5f}};
  const VoxelHashMap map(pts, 0.1);
  float d2 = 0;
  EXPECT_EQ(map.nearest({0.04f, 0, 0}, &d2), 1);
  EXPECT_NEAR(d2, 0.0001f, 1e-6f);
  EXPECT_EQ(map.nearest({-0.09f, 0, 0}), 0);
  EXPECT_EQ(map.nearest({0.3f, 0.3f, 0.3f}), -1);
}

TEST(VoxelHashMap, AnswersAsABruteForceSearchDoes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  std::vector<Eigen::Vector3f> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  const float radius = 0.03f;
  for (size_t queries : {size_t(0), size_t(1) << 20}) {  // without and with the neighbour index
    const VoxelHashMap map(pts, radius, queries);
    for (int q = 0; q < 2000; ++q) {
      const Eigen::Vector3f x(u(rng), u(rng), u(rng));
      int best = -1;
      float best_d2 = radius * radius;
      for (size_t i = 0; i < pts.size(); ++i) {
        const float d2 = (pts[i] - x).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best = int(i);
      }
      ASSERT_EQ(map.nearest(x), best) << "query " << q << ", " << queries << " queries";
    }
  }
}

TEST(VoxelHashMap, AmongAllowedLabelsAnswersAsAMapOfThosePointsAlone) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  std::vector<Eigen::Vector3f> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  const std::vector<uint8_t> allowed{1, 0, 1, 1, 0};
  const float radius = 0.03f;
  const VoxelHashMap unlabelled(pts, radius);
  auto check = [&](const std::vector<uint32_t>& label, const char* labelling) {
    std::vector<Eigen::Vector3f> kept;
    std::vector<int> kept_index;
    for (size_t i = 0; i < pts.size(); ++i)
      if (allowed[label[i]]) kept.push_back(pts[i]), kept_index.push_back(int(i));
    const VoxelHashMap alone(kept, radius, size_t(1) << 20);
    for (size_t queries : {size_t(0), size_t(1) << 20}) {  // without and with the neighbour index
      const VoxelHashMap all(pts, label, radius, queries);
      for (int q = 0; q < 2000; ++q) {
        const Eigen::Vector3f x(u(rng), u(rng), u(rng));
        const int j = alone.nearest(x);
        ASSERT_EQ(all.nearest(x, allowed), j < 0 ? -1 : kept_index[size_t(j)]) << labelling << ", query " << q;
        ASSERT_EQ(all.nearest(x), unlabelled.nearest(x)) << labelling << ": labels change nothing else";
      }
    }
  };
  std::vector<uint32_t> interleaved(pts.size()), in_runs(pts.size());  // in runs: views one after the other
  for (size_t i = 0; i < pts.size(); ++i) interleaved[i] = uint32_t(i % 5), in_runs[i] = uint32_t(i / 600);
  check(interleaved, "interleaved");
  check(in_runs, "in runs");
}

// Queries inside and around a sheet of points (a leaf: most queries of a partial overlap find
// nothing within the radius), against a brute-force scan.
TEST(VoxelHashMap, SaysWhetherAPointIsWithinTheRadiusAsABruteForceSearchDoes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f), off(-0.06f, 0.06f), wide(-0.3f, 0.3f);
  std::vector<Eigen::Vector3f> pts(2000);
  for (auto& p : pts) p = {u(rng), u(rng), 0.01f * u(rng)};
  const float radius = 0.02f;
  const VoxelHashMap plain(pts, radius), indexed(pts, radius, pts.size() * VoxelHashMap::kQueriesPerPointForNeighbours);
  int found = 0;
  for (int q = 0; q < 3000; ++q) {
    const Eigen::Vector3f x(wide(rng), wide(rng), off(rng));
    int best = -1;
    float best_d2 = radius * radius;
    bool any = false;
    for (size_t i = 0; i < pts.size(); ++i) {
      const float d2 = (pts[i] - x).squaredNorm();
      any = any || d2 <= radius * radius;
      if (d2 < best_d2) best_d2 = d2, best = int(i);
    }
    for (const VoxelHashMap* map : {&plain, &indexed}) {
      ASSERT_EQ(map->hasNeighbour(x), any) << "query " << q << (map == &plain ? "" : ", indexed");
      ASSERT_EQ(map->nearest(x), best) << "query " << q << (map == &plain ? "" : ", indexed");
    }
    found += best >= 0;
  }
  EXPECT_GT(found, 300);  // both cases well represented
  EXPECT_LT(found, 2700);
}

TEST(Fpfh, OurDescriptorsAreThoseOfPcl) {
  const SimulatedPlant plant(41);
  PointCloud grid = voxelDownsample(plant.view(0).cloud, 0.01);
  estimateNormals(grid, 0.025, Eigen::Vector3f::Zero());
  ASSERT_GT(grid.size(), 500u);
  const auto ours = fpfhFeatures(grid, 0.05), pcl = pclFpfh(grid, grid, 0.05);
  ASSERT_EQ(ours.size(), pcl.size());
  // Each descriptor sums to 300 (three histograms of 100): compare the L1 distance with that.
  // A pair whose angle falls on a bin edge may land in the next bin by float rounding (PCL
  // computes in a different order): a few descriptors differ by a percent or two, no more.
  double worst = 0, mean = 0;
  size_t off = 0;
  for (size_t i = 0; i < ours.size(); ++i) {
    double l1 = 0;
    for (size_t k = 0; k < 33; ++k) l1 += std::abs(ours[i][k] - pcl[i][k]);
    worst = std::max(worst, l1 / 300), mean += l1 / 300 / double(ours.size());
    off += l1 / 300 > 0.005;
  }
  EXPECT_LT(mean, 0.001);
  EXPECT_LT(worst, 0.03);
  EXPECT_LT(double(off), 0.01 * double(ours.size()));
}
