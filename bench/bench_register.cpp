// Registration: the paper's Table 2 reproduced on a simulated sugarcane pair, a suite over
// plants, separations, noise and scan kinds, and the real bunny pair.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>

#include "bench/bench_util.hpp"
#include "capture/ply_io.hpp"
#include "capture/preprocess.hpp"
#include "capture/trajectory.hpp"
#include "capture/view_preprocessing.hpp"
#include "eval/pose_error.hpp"
#include "register/fpfh_matching.hpp"
#include "register/registration.hpp"
#include "sim/plant_generator.hpp"
#include "sim/ray_scene.hpp"
#include "sim/scan_simulation.hpp"
#include "sim/surroundings.hpp"
#include "sim/tof_sensor.hpp"
#include "sim/view_planner.hpp"

namespace plantrec::bench {
namespace {

struct View {
  PointCloud cloud;
  Frame frame;
  std::optional<Eigen::Vector3d> up;
  Eigen::Isometry3d T_world_cam;
  std::optional<TurntableAxis> axis;  // target of a turntable pair
};

// One simulated depth frame; preprocessPair turns a pair of them into clouds.
View renderView(RayScene& scene, const TofSensor& sensor, const Eigen::Isometry3d& T_world_cam,
                const Eigen::Isometry3d& T_plant_cam, double turntable_angle, uint64_t seed, int index) {
  scene.setTurntableAngle(turntable_angle);
  View v;
  v.frame.index = index;
  v.frame.depth = sensor.render(scene, T_world_cam, seed, uint64_t(index)).depth;
  v.T_world_cam = T_plant_cam;
  return v;
}

// Preprocessing as `plantrec register` does it: range, flying pixels, floor, outliers; for
// turntable pairs the floor first, then the static background (preprocessFixedCameraViews).
void preprocessPair(View& source, View& target, const Scan& meta, bool turntable, double max_depth,
                    const std::vector<Frame>& background = {}) {
  ViewPreprocessingOptions p;
  p.max_depth = max_depth;
  p.remove_plane = true;
  std::vector<PreprocessedView> views;
  if (turntable) {
    std::vector<Frame> frames{source.frame, target.frame};
    frames.insert(frames.end(), background.begin(), background.end());
    const FixedCameraViews fixed = preprocessFixedCameraViews(frames, meta, p, 2);
    views = fixed.views;
    target.axis = fixed.axis;
  } else {
    for (const View* v : {&source, &target}) {
      ViewPreprocessingReport report;
      PreprocessedView pv;
      pv.cloud = preprocessView(v->frame, meta, p, &report);
      pv.up = report.up;
      views.push_back(pv);
    }
  }
  for (int k = 0; k < 2; ++k) {
    View& v = k == 0 ? source : target;
    v.cloud = views[size_t(k)].cloud;
    if (views[size_t(k)].up) v.up = views[size_t(k)].up->cast<double>();
  }
}

// Mean distance between each source point moved by the estimate and by the truth: the
// "mean Euclidean distance between corresponding points" of the paper.
double correspondingPointError(const PointCloud& source, const Eigen::Isometry3d& est, const Eigen::Isometry3d& truth) {
  double s = 0;
  for (const auto& p : source.points) s += (est.cast<float>() * p - truth.cast<float>() * p).norm();
  return source.empty() ? 0 : s / double(source.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Outcome {
  PoseError err;
  double seconds = 0;
  Verdict verdict = Verdict::Failed;
  bool success() const { return err.within(kSuccessRotationDeg, kSuccessTranslationMm); }
};

Outcome runMethod(RegistrationMethod m, const View& src, const View& tgt, const Scan& meta, uint64_t seed) {
  RegistrationOptions o;
  o.method = m;
  o.seed = seed;
  RegistrationInputs in;
  in.target_view = TargetView{meta.depth_intrinsics, tgt.frame.depth, 1000.0};
  in.source_up = src.up;
  in.target_up = tgt.up;
  in.turntable_axis = tgt.axis;
  const RegistrationResult r = registerPair(src.cloud, tgt.cloud, o, in);
  const Eigen::Isometry3d truth = tgt.T_world_cam.inverse() * src.T_world_cam;
  return {poseError(r.T_target_source, truth), r.totalSeconds(), r.verdict};
}

void paperTable(const BenchOptions& opt) {
  // The paper's views hold about 78,000 points. A 512x424 Kinect v2 sees at most ~20,000 points
  // of one simulated sugarcane plant at any distance (the leaves are narrow; closer crops the
  // plant), so the pair is taken with the Kinect v2 noise model at twice the resolution
  // (1024x848, same field of view) from 0.75 m: 77-79k points per view after preprocessing.
  const GeneratedPlant plant = generatePlant(plantSpecies("sugarcane"), 7, 2.0);
  RayScene scene;
  scene.add(plant.model, SceneMount::Fixed);
  scene.add(makeSurroundings(Surroundings::Floor, plant.model.mesh.bounds().min().z(), 1), SceneMount::Fixed);
  scene.commit();
  TofSensorModel model;
  CameraIntrinsics& K = model.depth;
  K.width *= 2, K.height *= 2, K.fx *= 2, K.fy *= 2, K.cx = 2 * K.cx + 0.5, K.cy = 2 * K.cy + 0.5;
  const TofSensor sensor{model};
  const Scan meta = simulatedScanMetadata(sensor.model(), true);
  const double sep = 35.0 * M_PI / 180;
  auto eye = [&](double az) { return Eigen::Vector3d(0.75 * std::cos(az), 0.75 * std::sin(az), 0.75); };
  const Eigen::Isometry3d Ts = lookAt(eye(sep), {0, 0, 0.5}), Tt = lookAt(eye(0), {0, 0, 0.5});
  View src = renderView(scene, sensor, Ts, Ts, 0, opt.seed, 1);
  View tgt = renderView(scene, sensor, Tt, Tt, 0, opt.seed, 0);
  preprocessPair(src, tgt, meta, false, 1.6);
  const Eigen::Isometry3d truth = tgt.T_world_cam.inverse() * src.T_world_cam;
  std::printf("\n## Registration: the paper's Table 2 on a simulated sugarcane pair (35 deg apart, %zu and %zu points, %dx%d)\n\n",
              src.cloud.size(), tgt.cloud.size(), K.width, K.height);
  std::printf("| method | paper's error (mean corresponding-point distance) | rotation error | translation error | time | verdict |\n");
  std::printf("|---|---|---|---|---|---|\n");
  std::map<std::string, double> times;
  std::string stages;
  for (auto m : {RegistrationMethod::Icp, RegistrationMethod::Paper, RegistrationMethod::GncIcp}) {
    RegistrationOptions o;
    o.method = m;
    o.seed = opt.seed;
    RegistrationInputs in;
    in.target_view = TargetView{meta.depth_intrinsics, tgt.frame.depth, 1000.0};
    in.source_up = src.up;
    in.target_up = tgt.up;
    RegistrationResult r = registerPair(src.cloud, tgt.cloud, o, in);
    if (m == RegistrationMethod::GncIcp) {
      // gnc-icp takes a fraction of a second, where a busy moment of the shared machine weighs:
      // the run of median time of five (the same result each time: it is deterministic).
      std::vector<RegistrationResult> runs{r};
      for (int k = 0; k < 4; ++k) runs.push_back(registerPair(src.cloud, tgt.cloud, o, in));
      std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.totalSeconds() < b.totalSeconds(); });
      r = runs[2];
    }
    const PoseError e = poseError(r.T_target_source, truth);
    times[registrationMethodName(m)] = r.totalSeconds();
    if (m == RegistrationMethod::GncIcp)
      for (const auto& st : r.times) stages += (stages.empty() ? "" : ", ") + st.stage + " " + std::to_string(int(1e3 * st.seconds)) + " ms";
    std::printf("| %s | %.2f cm | %.3f deg | %.2f mm | %.3f s | %s |\n", registrationMethodName(m),
                100 * correspondingPointError(src.cloud, r.T_target_source, truth), e.rotation_deg, e.translation_mm,
                r.totalSeconds(), verdictName(r.verdict));
  }
  std::printf("| paper, as published (PCL 1.8.1, 78,230 points) | icp 3.42 cm, 66.3 s; NARF+FPFH+SAC-IA+ICP 0.78 cm, 187.4 s | | | | |\n");
  std::printf("\ngnc-icp stages (its median run of 5): %s\n", stages.c_str());
  // FPFH on gnc-icp's 1 cm grid of the source: PCL's FPFHEstimationOMP against fpfh.hpp's.
  PointCloud grid = voxelDownsample(src.cloud, 0.01);
  estimateNormals(grid, 0.025, Eigen::Vector3f::Zero());
  const Timing t_pcl = timeRepeated(opt.seconds, [&] { pclFpfh(grid, grid, 0.05); });
  const Timing t_own = timeRepeated(opt.seconds, [&] { fpfhFeatures(grid, 0.05); });
  std::printf("FPFH of %zu points (5 cm radius): PCL %.1f ms, plantrec %.1f ms (%.1fx)\n", grid.size(), 1e3 * t_pcl.median,
              1e3 * t_own.median, t_pcl.median / t_own.median);
  std::printf("speed-up of gnc-icp over paper, same run: %.0fx (target >= 300x)\n", times["paper"] / times["gnc-icp"]);
}

void suite(const BenchOptions& opt) {
  const std::vector<double> separations{15, 30, 45, 60, 90};
  const int plants = opt.quick ? 2 : 5;
  struct Cell {
    std::vector<double> rot, trans, secs;
    int n = 0, ok = 0, failures = 0, flagged = 0;
  };
  std::map<std::pair<std::string, int>, Cell> cells;  // (method, separation)
  int pairs = 0;
  for (int p = 0; p < plants; ++p) {
    const std::string species = p % 5 < 3 ? "sugarcane" : "maize";
    const GeneratedPlant plant = generatePlant(plantSpecies(species), uint64_t(100 + p));
    for (int kind = 0; kind < 2; ++kind) {
      const bool turntable = kind == 1;
      for (double noise : {1.0, 2.0}) {
        RayScene scene;
        scene.add(plant.model, turntable ? SceneMount::Turntable : SceneMount::Fixed);
        scene.add(makeSurroundings(turntable ? Surroundings::Clutter : Surroundings::Floor,
                                   plant.model.mesh.bounds().min().z(), uint64_t(p)), SceneMount::Fixed);
        scene.commit();
        TofSensorModel model;
        model.noise_scale = noise;
        const TofSensor sensor{model};
        const Scan meta = simulatedScanMetadata(model, true);
        const uint64_t seed = opt.seed + uint64_t(1000 * p + 10 * kind + int(noise));
        auto view = [&](double deg, int index) {
          const double a = deg * M_PI / 180;
          if (turntable) {
            const Eigen::Isometry3d T_world_cam = lookAt({1.4, 0, 0.8}, {0, 0, 0.45});
            return renderView(scene, sensor, T_world_cam, Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitZ()) * T_world_cam, a,
                              seed, index);
          }
          const Eigen::Isometry3d T = lookAt({1.4 * std::cos(a), 1.4 * std::sin(a), 0.8}, {0, 0, 0.45});
          return renderView(scene, sensor, T, T, 0, seed, index);
        };
        // A turntable scan has more frames than the pair: 8 more turns teach the static background.
        std::vector<Frame> background;
        if (turntable)
          for (int b = 0; b < 8; ++b) background.push_back(view(22.5 + 45 * b, 100 + b).frame);
        for (size_t k = 0; k < separations.size(); ++k) {
          View target = view(0, 0), source = view(separations[k], int(k) + 1);
          preprocessPair(source, target, meta, turntable, turntable ? 2.0 : 2.2, background);
          ++pairs;
          for (auto m : {RegistrationMethod::Icp, RegistrationMethod::Paper, RegistrationMethod::GncIcp}) {
            if (("," + opt.methods + ",").find("," + std::string(registrationMethodName(m)) + ",") == std::string::npos) continue;
            const Outcome out = runMethod(m, source, target, meta, seed);
            if (!out.success())
              std::fprintf(stderr, "\n  %s failed: %s seed %d, %s, noise %.0fx, %.0f deg: %.2f deg / %.1f mm, verdict %s",
                           registrationMethodName(m), species.c_str(), 100 + p, turntable ? "turntable" : "orbit", noise,
                           separations[k], out.err.rotation_deg, out.err.translation_mm, verdictName(out.verdict));
            Cell& c = cells[{std::string(registrationMethodName(m)) + (turntable ? " | turntable" : " | orbit"), int(separations[k])}];
            ++c.n;
            c.rot.push_back(out.err.rotation_deg);
            c.trans.push_back(out.err.translation_mm);
            c.secs.push_back(out.seconds);
            if (out.success()) ++c.ok;
            else ++c.failures, c.flagged += out.verdict != Verdict::Ok;
          }
        }
      }
    }
    std::fprintf(stderr, "\r  registration suite: plant %d/%d", p + 1, plants);
  }
  std::fprintf(stderr, "\n");
  std::printf("\n## Registration suite: %d plants (sugarcane, maize) x orbit/turntable x noise 1x/2x, %d pairs per method\n\n",
              plants, pairs);
  std::printf("success = rotation error < %.0f deg and translation error < %.0f mm; flagged = failures whose verdict is not ok\n\n",
              kSuccessRotationDeg, kSuccessTranslationMm);
  std::printf("| method | scan | separation | success | median rotation error | median translation error | median time | failures flagged |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const char* m : {"icp", "paper", "gnc-icp"})
    if (("," + opt.methods + ",").find("," + std::string(m) + ",") != std::string::npos)
    for (const char* kind : {" | orbit", " | turntable"})
      for (double s : separations) {
      const Cell& c = cells[{std::string(m) + kind, int(s)}];
      std::printf("| %s%s | %.0f deg | %d/%d (%.0f %%) | %.3f deg | %.2f mm | %.3f s | %d/%d |\n", m, kind, s, c.ok, c.n,
                  100.0 * c.ok / std::max(1, c.n), median(c.rot), median(c.trans), median(c.secs), c.flagged, c.failures);
    }
}

void bunny(const BenchOptions& opt) {
  const std::filesystem::path dir = std::filesystem::path(PLANTREC_SHARED_DATA) / "bunny";
  if (!std::filesystem::exists(dir / "bun000.ply")) {
    std::printf("\n(bunny pair: ../shared/data/bunny absent, skipped)\n");
    return;
  }
  const PointCloud target = readPlyCloud(dir / "bun000.ply"), source = readPlyCloud(dir / "bun045.ply");
  std::ifstream in(dir / "T_bun000_from_bun045.txt");
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) in >> M(i / 4, i % 4);
  const Eigen::Isometry3d truth = rigidFromMatrix(M, "bunny ground truth");
  std::printf("\n## Registration: the real bunny pair (Stanford, about 45 deg apart)\n\n");
  std::printf("| method | rotation error | translation error | time | verdict |\n|---|---|---|---|---|\n");
  for (auto m : {RegistrationMethod::Icp, RegistrationMethod::Paper, RegistrationMethod::GncIcp}) {
    RegistrationOptions o;
    o.method = m;
    o.seed = opt.seed;
    o.voxel = 0.004;  // the bunny is 15 cm tall
    o.fine_voxel = 0.0015;
    o.quality.inlier_distance = 0.003;
    const RegistrationResult r = registerPair(source, target, o);
    const PoseError e = poseError(r.T_target_source, truth);
    std::printf("| %s | %.3f deg | %.2f mm | %.3f s | %s |\n", registrationMethodName(m), e.rotation_deg, e.translation_mm,
                r.totalSeconds(), verdictName(r.verdict));
  }
}

}  // namespace

void benchRegistration(const BenchOptions& opt) {
  auto want = [&](const char* part) { return std::string(part).find(opt.filter) != std::string::npos; };
  if (want("table 2")) paperTable(opt);
  if (want("suite")) suite(opt);
  if (want("bunny")) bunny(opt);
}

}  // namespace plantrec::bench
