// The whole reconstruction of one plant from a scan folder: preprocess every view, register
// neighbours (odometry) and overlapping views (loop closures, chosen from the current pose
// estimate), solve the pose graph, then fuse the registered views into a TSDF mesh and a
// cleaned point cloud.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "capture/scan.hpp"
#include "capture/view_preprocessing.hpp"
#include "fuse/capture_diagnosis.hpp"
#include "fuse/cycle_check.hpp"
#include "fuse/loop_closures.hpp"
#include "fuse/model_crop.hpp"
#include "fuse/multiview_refinement.hpp"
#include "fuse/plant_frame.hpp"
#include "fuse/scan_turn_check.hpp"
#include "fuse/plant_isolation.hpp"
#include "fuse/pose_graph.hpp"
#include "fuse/tsdf_volume.hpp"
#include "fuse/view_consistency.hpp"
#include "register/registration.hpp"

namespace plantrec {

struct ReconstructionOptions {
  ReconstructionOptions() {
    preprocessing.remove_plane = true;   // plants stand on floors and tables
    preprocessing.voxel_size = 0.002;    // before outlier removal and normals: 3-4x fewer points
    preprocessing.isolate_plant = true;  // the plant, not the room: what the camera is aimed at
    // Pairs registered on the plant with what stands near it (within max_depth, floor removed):
    // around an orbit the pot, boxes, benches and poles stand still with the plant, and their
    // lever arm pins the turn about a small plant's axis, which its own leaves barely do. Bench
    // capture, a pepper in daylight clutter, pairs 30° apart: 0.3–8° off on the plant alone,
    // 0.01–0.1° with its surroundings. Not for turntables (their background does not turn).
    preprocessing.keep_surroundings = true;
    // Depth smoothed before it becomes a cloud (capture/depth_smoothing.hpp), the range σ 2.5x
    // each frame's measured noise: as the noise grows, the fine fit's own optimum drifts off the
    // truth (thin leaves' edges in a thick noise slab), and smoothing brings it back. Bench noise
    // (30° greenhouse pairs, 2 plants of 3 species; the fine fit started at the truth, median
    // error), raw -> smoothed: indoor 0.6 -> 0.6 mm, indoor 3x noise 2.9 -> 1.3, daylight
    // 2.9 -> 2.5, daylight 3x 6.4 -> 2.9, 6x 10.6 -> 4.0 mm (12 mm measured noise). A range of
    // 4x the noise: as 2.5x within 0.3 mm (1 plant each). Only frames noisier than
    // preprocessing.depth_smoothing_min_noise (6 mm): calmer ones lose traits to it.
    preprocessing.depth_smoothing_in_sigmas = 2.5;
    // Finer than a single pair's default (4 mm): the rotation error of a view moves the plant
    // by error × distance, and the pairwise errors carry a bias that grows with the grid.
    // Bench fuse, fine voxel 3 / 2 mm: ATE 0.70 / 0.53 mm (2x12 orbit),
    // 1.31 / 1.13 mm (2x noise; cloud F@5mm 0.915 / 0.922, ceiling 0.947), turntable 0.61 /
    // 0.55 mm; 2 mm costs +0.5 to +1.2 s per 24 views.
    registration.fine_voxel = 0.002;
  }
  RegistrationOptions registration;        // method, voxels, seed
  ViewPreprocessingOptions preprocessing;  // defaults: sensor range up to max_depth, floor removed
  // m: the one depth limit of a reconstruction — preprocessing and fusion both take it
  // (preprocessing.max_depth and tsdf.max_depth are set from it).
  double max_depth = 2.5;
  TsdfOptions tsdf;
  // Voxels seen near the surface by fewer views give no surface: the noise sheets around leaves
  // seen once go. Mesh F@5mm (bench fuse), min views 1 / 2 / 3: sugarcane 2x12 orbit
  // 0.74 / 0.90 / 0.93, 8 views at 45° – / 0.95 / 0.83; a count, unlike a weight sum, does not
  // depend on the camera distance.
  int mesh_min_views = 2;
  // Mesh decimation (fuse/mesh_decimation.hpp): vertices within cells of this size merge; 0 keeps
  // every triangle. The demo's 24-view mesh: 1.06 M triangles; 4 mm cells keep 15 % of them
  // (mesh F@5mm 0.90 -> 0.86, +2.4 s).
  double mesh_decimation_cell = 0;  // m
  double cloud_voxel = 0.002;              // fused cloud grid, m
  // The floor in the fused mesh and cloud (a room: the floor is part of the scene; no world-space
  // isolation then). With preprocessing.remove_plane (the default) it is still found and left out
  // of what is registered: in a pair's clouds it lets the views turn about its normal and
  // slide along it at a near-perfect fit, and without it no up, no turn check, no plant axis sweep
  // and no floor in the pose graph. A sugarcane orbit, 12 views at 30°, floor registered:
  // "registered 12", worst view 168° / 1301 mm off, no warning. Orbit scans (a turntable's floor
  // is static background).
  bool floor_in_model = false;
  LoopClosureOptions loop_closures;  // which pairs beyond the frame order (fuse/loop_closures.hpp)
  // The floor (the plane preprocessing removes) as one plane for all views in the pose graph:
  // it holds the cameras' tilt, which a ring's relative poses barely see (pose_graph.hpp).
  // Bench fuse, 2x noise: F@5mm 0.922 -> 0.941 (ceiling 0.947). Orbit scans; a turntable's
  // camera does not move against its floor.
  bool floor_constraints = true;
  // After the pairs, their turn figures taken together (fuse/scan_turn_check.hpp): a scan whose
  // pairs mostly leave the turn free keeps no pair near the line. Orbit scans.
  ScanTurnCheckOptions scan_turns;
  // Before the pose graph, every triangle of views: an edge its triangles contradict is left out.
  bool check_cycles = true;
  CycleCheckOptions cycle_check;
  // Then an uncertain pair no loop of views runs through places no view (fuse/uncorroborated_edges.hpp).
  // Orbit and turntable scans; with known poses the poses corroborate.
  bool check_corroboration = true;
  PoseGraphOptions pose_graph;  // the solver, its pruning, the floor's weights
  // After the pose graph, each view against the overlapping others (fuse/view_consistency.hpp):
  // a view they contradict is left out and the graph solved again without its edges. Orbit scans
  // only (reconstruction.cpp says why not a turntable).
  bool check_view_consistency = true;
  ViewConsistencyOptions view_consistency;
  // After the pose graph, each view onto the overlapping others (multiview_refinement.hpp).
  MultiviewRefinementOptions refinement;
  // A fixed camera before a turntable (scan.json "rig": "turntable", or set here): what stays
  // in place from frame to frame (room, pot, turntable) is removed before registration.
  std::optional<bool> static_background;
  // ...and once the views are registered, static pixels within this distance of the turntable
  // axis (pot, stalk base) come back for the fusion.
  bool restore_axis = true;
  double axis_radius = 0.15;  // m
  // Once registered, the plant isolated again in the world (with preprocessing.isolate_plant and a
  // floor): what the views kept of the room goes before fusion. Its gap is preprocessing's.
  PlantIsolationOptions isolation;
  // The paper's crop box on the finished model (fuse/model_crop.hpp): for what the isolation
  // misses. Not applied to the ceiling (the true-pose fusion), which the truth bounds already.
  std::optional<ModelCrop> crop;
  std::function<void(const std::string& stage, int done, int total)> progress;
};

// Where a pose-graph edge came from: a pairwise registration of the scan's views, or the caller
// (ReconstructionInputs::given_edges: a relative pose known otherwise — a manual alignment, or
// in the tests a wrong edge the graph must survive).
enum class EdgeOrigin { Registered, Given };

struct ReconstructionEdge {
  PoseGraphEdge edge;
  RegistrationResult pairwise;       // empty for given edges
  bool kept = false;                 // by the pose graph
  EdgeOrigin origin = EdgeOrigin::Registered;
  // The cycle check (fuse/cycle_check.hpp) blamed it: left out of the pose graph.
  bool cycle_inconsistent = false;
  int cycles = 0, failed_cycles = 0;  // triangles of views through it, and how many failed
};

// The same fusion on given poses (the ground truth): what the sensor and the views allow.
struct CeilingModel {
  PointCloud cloud;
  TriangleMesh mesh;  // in the frame of the given poses
};

struct Reconstruction {
  // Per view. The world is the plant frame (z up, origin on the floor under the plant, x
  // towards the model's first view; fuse/plant_frame.hpp) when the floor gave the up direction, else that view's
  // camera frame, or the frame of the known poses. `frame` says which, and how it was found.
  std::vector<Eigen::Isometry3d> T_world_cam;
  PlantFrame frame;  // T_plant_world maps the model's first camera frame (the registration's world) into it
  std::vector<bool> registered;                // in the model's group (components[0])
  std::vector<ReconstructionEdge> edges;      // usable pairs: the pose graph's edges
  std::vector<ReconstructionEdge> rejected;   // pairs tried whose verdict kept them out of the graph
  // Groups of views the pose graph's kept edges connect; [0] made the model: the largest (of
  // equal ones, the one with the lowest view). Its first view is the world's anchor.
  std::vector<std::vector<int>> components;
  int floor_views = 0;                         // registered views whose floor plane the pose graph used
  // m, per view: the recorded frame's depth noise (capture/depth_smoothing.hpp, frameDepthNoise;
  // empty: too few flat windows) — a real Kinect v2 in a daylight greenhouse: 6–10 mm.
  std::vector<std::optional<double>> depth_noise;
  bool turntable = false;
  // Turntable scans: the static pixels about the axis brought back for the fusion
  // (ReconstructionOptions::restore_axis); empty when no axis was found or none was looked for.
  std::optional<size_t> axis_pixels_restored;
  // Pairs were registered on the plant with what stood near it (ReconstructionOptions'
  // preprocessing.keep_surroundings) — false for turntables, and when the plant moved against it.
  bool registered_on_surroundings = false;
  PointCloud cloud;
  TriangleMesh mesh;
  std::vector<ViewDisagreement> disagreeing;  // views left out after the pose graph, in the order they went
  CycleCheckSummary cycle_check;  // its triangles of views, how many failed, the tolerances
  PlantIsolationResult isolation;  // what the world-space isolation kept (per-view masks cleared)
  ModelCropResult crop;            // what ReconstructionOptions::crop kept
  SurfaceCoverage coverage;  // of the fused surface by the registered views
  // The share of the fused cloud's coloured points that are plant-green (excess green,
  // capture/excess_green.hpp); empty without colour.
  std::optional<double> green_share;
  CaptureDiagnosis diagnosis;  // views left out and why, neighbours' separation, advice
  std::optional<CeilingModel> ceiling;  // when reconstructScan was given ceiling poses
  std::vector<StageTime> times;
  std::vector<std::string> warnings;
};

// The checks between the pairs and the pose graph (fuse/scan_turn_check, fuse/uncorroborated_edges)
// leave edges out this way: the edges of `rec.edges` that `pick` selects (by index; it sees
// rec.edges[index] before that edge moves) go, `mark`ed first, to the end of `rec.rejected` in
// their order. Returns how many went.
int rejectEdges(Reconstruction& rec, const std::function<bool(size_t)>& pick, const std::function<void(ReconstructionEdge&)>& mark);

// What a reconstruction may be given besides its scan.
struct ReconstructionInputs {
  std::vector<PoseGraphEdge> given_edges;  // added to the registered ones (EdgeOrigin::Given)
  // One pose per frame (e.g. the truth): the views, once preprocessed, are fused on them too
  // (Reconstruction::ceiling) — as fuseWithPoses, without preprocessing them again.
  std::optional<std::vector<Eigen::Isometry3d>> ceiling_poses;
};

// Throws std::runtime_error with the scan's name for a scan that cannot be reconstructed (one
// frame, no depth in any frame), std::invalid_argument for ceiling poses not one per frame.
Reconstruction reconstructScan(const Scan& scan, const ReconstructionOptions& options, const ReconstructionInputs& inputs = {});

// The same preprocessing and fusion with given poses (e.g. the ground truth: the ceiling that
// the sensor allows); no registration.
Reconstruction fuseWithPoses(const Scan& scan, const std::vector<Eigen::Isometry3d>& T_world_cam,
                             const ReconstructionOptions& options);

}  // namespace plantrec
