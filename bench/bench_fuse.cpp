// Whole reconstructions of simulated scans: time per stage, per-view errors, F-score at 5 mm
// against the same fusion on the true poses, TSDF integration time per frame.
#include <algorithm>
#include <cstdio>
#include <string>

#include "bench/bench_util.hpp"
#include "capture/pixel_rays.hpp"
#include "capture/surface_model.hpp"
#include "capture/view_preprocessing.hpp"
#include "eval/reconstruction_evaluation.hpp"
#include "fuse/reconstruction.hpp"
#include "sim/plant_generator.hpp"
#include "sim/scan_simulation.hpp"

namespace plantrec::bench {
namespace {

struct Case {
  const char* name;
  const char* species;
  double noise;
  int rings;          // orbit rings of `views` views; 0: turntable of `views` steps
  int views;
  Surroundings scene;
};

}  // namespace

void benchFusion(const BenchOptions& opt) {
  std::vector<Case> cases{{"sugarcane orbit 2x12", "sugarcane", 1.0, 2, 12, Surroundings::Floor},
                          {"sugarcane orbit 2x12, 2x noise", "sugarcane", 2.0, 2, 12, Surroundings::Floor},
                          {"maize orbit 2x12", "maize", 1.0, 2, 12, Surroundings::Floor},
                          {"sugarcane 8 views at 45 deg", "sugarcane", 1.0, 1, 8, Surroundings::Floor},
                          {"sugarcane turntable 24, clutter", "sugarcane", 1.0, 0, 24, Surroundings::Clutter}};
  if (opt.quick) cases.resize(1);
  cases.erase(std::remove_if(cases.begin(), cases.end(), [&](const Case& c) { return std::string(c.name).find(opt.filter) == std::string::npos; }),
              cases.end());
  std::printf("\n## Reconstruction of simulated scans (%d threads)\n\n", threads());
  std::printf("| scan | views registered | worst view error | ATE | F@5mm cloud (ceiling) | F@5mm mesh (ceiling) | time: preprocess / odometry / loops / graph / refine / tsdf / cloud | total |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "plantrec-bench-fuse";
  for (const Case& c : cases) {
    const GeneratedPlant plant = generatePlant(plantSpecies(c.species), opt.seed + 30);
    ScanSimulationOptions so;
    so.sensor.noise_scale = c.noise;
    so.surroundings = c.scene;
    so.seed = opt.seed;
    if (c.rings > 0) {
      OrbitPlan p;
      p.views_per_ring = c.views;
      p.ring_heights = c.rings == 2 ? std::vector<double>{0.6, 1.2} : std::vector<double>{0.8};
      so.orbit = p;
    } else {
      TurntablePlan t;
      t.steps = c.views;
      so.turntable = t;
    }
    const std::filesystem::path dir = root / c.name;
    std::filesystem::remove_all(dir);
    const Scan scan = simulateScan(plant.model, &plant.traits, so, dir);
    ReconstructionOptions o;
    o.registration.seed = opt.seed;
    Reconstruction rec;
    const double total = timeOnce([&] { rec = reconstructScan(scan, o); });
    std::vector<Eigen::Isometry3d> truth;
    for (const auto& f : scan.frames) truth.push_back(*f.T_world_cam_truth);
    const auto ev = evaluateReconstruction(rec.T_world_cam, truth, rec.registered, &rec.mesh, &rec.cloud, plant.model.mesh);
    const Reconstruction ceil = fuseWithPoses(scan, truth, o);
    const auto cev = evaluateReconstruction(truth, truth, {}, &ceil.mesh, &ceil.cloud, plant.model.mesh);
    int registered = 0;
    for (bool r : rec.registered) registered += r;
    auto t = [&](const char* stage) {
      for (const auto& s : rec.times)
        if (s.stage == stage) return s.seconds;
      return 0.0;
    };
    std::printf("| %s | %d/%zu | %.3f deg, %.2f mm | %.2f mm | %.3f (%.3f) | %.3f (%.3f) | %.1f / %.1f / %.1f / %.2f / %.2f / %.1f / %.1f s | %.1f s |\n",
                c.name, registered, scan.frames.size(), ev.trajectory.max_rotation_deg, ev.trajectory.max_translation_mm,
                ev.trajectory.ate_rmse_mm, ev.cloud->scores[0].f, cev.cloud->scores[0].f, ev.mesh->scores[0].f,
                cev.mesh->scores[0].f, t("load + preprocess"), t("odometry"), t("loop closures"), t("pose graph"),
                t("multiview refinement"), t("tsdf + mesh"), t("fused cloud"), total);
    std::filesystem::remove_all(dir);
  }
  std::printf("targets: 24 views in under 10 s; every view within 0.5 deg and 3 mm; F@5mm >= 0.98 of the ceiling\n");
}

// TSDF integration of 512x424 frames: one frame raw (room, floor and all), cut to the plant's
// box, and as the pipeline fuses it (the depth behind what preprocessing kept), each into a
// fresh volume and into one that already holds its blocks; and a whole ring of 12 preprocessed
// frames, with colour, into one volume, the pipeline's case, per frame.
void benchTsdf(const BenchOptions& opt) {
  const GeneratedPlant plant = generatePlant(plantSpecies("sugarcane"), opt.seed + 30);
  ScanSimulationOptions so;
  so.surroundings = Surroundings::Room;
  so.seed = opt.seed;
  OrbitPlan p;
  p.views_per_ring = 12;
  p.ring_heights = {0.8};
  so.orbit = p;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "plantrec-bench-tsdf";
  std::filesystem::remove_all(dir);
  const Scan scan = simulateScan(plant.model, &plant.traits, so, dir);
  const ReconstructionOptions o;
  ViewPreprocessingOptions pre = o.preprocessing;
  pre.max_depth = o.max_depth;
  std::vector<cv::Mat> masked;  // depth frames as the pipeline fuses them
  std::vector<Eigen::Isometry3d> poses;
  for (size_t i = 0; i < scan.frames.size(); ++i) {
    const Frame f = loadFrame(scan, i);
    const PointCloud kept = preprocessView(f, scan, pre);  // floor, range, outliers gone
    masked.push_back(keptDepth(f, kept, scan.depth_intrinsics));
    poses.push_back(*scan.frames[i].T_world_cam_truth);
  }
  // View 0 as recorded, and cut to the plant's bounding box (+1 cm): plant, pot and the floor
  // beneath, a frame three times the pipeline's.
  const cv::Mat raw = loadFrame(scan, 0).depth;
  cv::Mat boxed = cv::Mat::zeros(raw.size(), CV_16UC1);
  const Eigen::AlignedBox3f box = plant.model.mesh.bounds();
  const auto rays = pixelRays(scan.depth_intrinsics);
  for (int v = 0; v < raw.rows; ++v)
    for (int u = 0; u < raw.cols; ++u) {
      const uint16_t d = raw.at<uint16_t>(v, u);
      const Eigen::Vector3f q = poses[0].cast<float>() * (rays[size_t(v) * raw.cols + u] * float(d / scan.depth_scale));
      if (d && box.exteriorDistance(q) < 0.01f) boxed.at<uint16_t>(v, u) = d;
    }
  std::printf("\n## TSDF integration of 512x424 frames (%d threads; 3 mm voxels, 12 mm truncation; target < 10 ms)\n\n",
              threads());
  std::printf("| frames | valid pixels | blocks | into a fresh volume | into a volume holding the blocks |\n|---|---|---|---|---|\n");
  const char* names[3] = {"raw (room, floor, plant)", "plant's box (plant, pot, floor beneath)", "preprocessed (as fused)"};
  for (int which = 0; which < 3; ++which) {
    const cv::Mat& depth = which == 0 ? raw : which == 1 ? boxed : masked[0];
    size_t blocks = 0;
    const Timing t = timeRepeated(opt.seconds, [&] {
      TsdfVolume volume(o.tsdf);
      volume.integrate(depth, scan.depth_scale, scan.depth_intrinsics, poses[0]);
      blocks = volume.blockCount();
    });
    TsdfVolume warm(o.tsdf);
    const Timing t_warm =
        timeRepeated(opt.seconds, [&] { warm.integrate(depth, scan.depth_scale, scan.depth_intrinsics, poses[0]); });
    std::printf("| one, %s | %d | %zu | %.1f ms | %.1f ms |\n", names[which],
                cv::countNonZero(depth), blocks, 1e3 * t.median, 1e3 * t_warm.median);
  }
  size_t blocks = 0;
  int pixels = 0;
  for (const cv::Mat& m : masked) pixels += cv::countNonZero(m);
  const cv::Mat green(masked[0].size(), CV_8UC3, cv::Scalar(40, 140, 60));  // colour costs the same whatever it is
  auto all_frames = [&](TsdfVolume& v) {
    for (size_t i = 0; i < masked.size(); ++i) v.integrate(masked[i], scan.depth_scale, scan.depth_intrinsics, poses[i], green);
  };
  const Timing t_scan = timeRepeated(opt.seconds, [&] {
    TsdfVolume volume(o.tsdf);
    all_frames(volume);
    blocks = volume.blockCount();
  });
  TsdfVolume warm(o.tsdf);
  all_frames(warm);
  const Timing t_scan_warm = timeRepeated(opt.seconds, [&] { all_frames(warm); });
  std::printf("| %zu preprocessed frames of a ring, with colour, into one volume (the pipeline's case), per frame | %d | %zu | %.1f ms | %.1f ms |\n",
              masked.size(), pixels / int(masked.size()), blocks, 1e3 * t_scan.median / double(masked.size()),
              1e3 * t_scan_warm.median / double(masked.size()));
  std::filesystem::remove_all(dir);
}

}  // namespace plantrec::bench
