// Every tuning number of the default method (gnc-icp), in one place, with its default and where
// it comes from. Distances are in units of the registration's grids (RegistrationOptions::voxel
// v, fine_voxel f) so that the settings follow the grid a caller chooses. "The suite" is the
// pair suite of `plantrec_bench register`, where the figures quoted were measured.
#pragma once

namespace plantrec {

// One scale of robust point-to-plane ICP, relative to its grid g.
struct IcpScaleSettings {
  double grid_factor = 1;         // the grid: g = grid_factor × (v or f)
  double radius_in_grids = 3;     // correspondence radius (and 3σ of the Geman–McClure kernel)
  int max_iterations = 30;
};

struct GncIcpSettings {
  // Normals estimated where the clouds bring none: PCA over 2.5 grid cells (Open3D's pipeline
  // takes 2 voxels; 2.5 is plantrec's value since its first version, not re-measured).
  double normal_radius_in_grids = 2.5;

  // --- The initial guess (RegistrationInputs::initial_guess), tried first.
  // ICP from it on the 1-voxel grid; it is taken, without the global search, when the fit is
  // `ok` (or uncertain through noise alone) with this share of inliers within
  // guess_inlier_in_voxels, and its fine fit is too; anything less is searched
  // (values since the guess path was added, not re-measured).
  IcpScaleSettings guess_scale{1, 3, 30};
  double guess_inlier_in_voxels = 1.5;
  double guess_min_inlier_ratio = 0.8;

  // --- Hypothesis sources.
  size_t min_points_for_features = 10;  // fewer on either grid: no features, no matches
  // FPFH radius: 5 voxels, as Open3D's global registration pipeline (Rusu et al. 2009 take a
  // radius wider than the normals').
  double fpfh_radius_in_voxels = 5;
  // GNC-TLS residual bound (Yang et al. 2020's c̄), in voxels: matched points lie on grids of one
  // voxel, so right matches differ by about a voxel (the value since the first version).
  double gnc_noise_bound_in_voxels = 1.5;
  int gnc_min_inliers = 3;  // a rigid pose needs three
  // Gravity-aligned 2-point RANSAC (register/robust_pose.hpp): support within 2 voxels.
  double gravity_inlier_in_voxels = 2;
  // The axis sweeps (a turntable's, a plant's): the overlap score every `sweep_step_deg` of the
  // turn; the best `sweep_peaks` local maxima at least `sweep_peak_separation_deg` apart become
  // hypotheses (features on thin leaves are often too few; the sweep needs none).
  double sweep_step_deg = 1;        // a turntable's: its axis is known to millimetres
  // A plant's axis point is known to a centimetre or two (capture/plant_axis.hpp): a finer step
  // than the coarse ICP's reach buys nothing. Capture bench (12-view daylight rings): the pairs at
  // 30/60/90° as with a 1° step (one 90° pair more right), with a third of the score evaluations.
  // 0: no plant axis sweep.
  double plant_sweep_step_deg = 3;
  int sweep_peaks = 3;
  double sweep_peak_separation_deg = 10;

  // --- Ranking (register/hypothesis_ranking.hpp). Score: source points within
  // score_radius_in_voxels of the target, discounted by the share the target camera saw through.
  // Wide, so that a hypothesis a few centimetres off still scores.
  double score_radius_in_voxels = 5;
  // Every hypothesis is scored on a grid this many voxels wide (a third of the points), the best
  // `ranked_on_fine_grid` again on the 1-voxel grid, which orders them (ranked on the coarse grid
  // alone, one turntable pair of the suite put a wrong hypothesis first and failed).
  double coarse_grid_in_voxels = 2;
  size_t ranked_on_fine_grid = 8;

  // --- Coarse refinement of the best hypotheses, in rank order.
  size_t max_refined = 6;
  // Hypotheses within this of one already refined are skipped (RANSAC's come in clusters).
  double same_hypothesis_deg = 2, same_hypothesis_m = 0.02;
  // Refinements that end within this of an earlier one are not refined further.
  double same_optimum_deg = 0.5, same_optimum_m = 0.005;
  IcpScaleSettings wide_scale{2, 3, 20};    // on the coarse grid: 6 voxels of reach
  IcpScaleSettings coarse_scale{1, 3, 30};  // on the 1-voxel grid
  // The coarse scale refines within 3 voxels, which does not double a score: a hypothesis that
  // scores under this share of the best so far after the wide scale is dropped.
  double min_score_share = 0.5;

  // --- Fine refinement of the winner, on the fine grid f.
  IcpScaleSettings fine_scale{1, 3, 30};
  // A turntable moves the plant by a turn about its axis: one degree of freedom where the free
  // fit has six to spend on noise. The best turn replaces the free pose when its robust cost is
  // within this factor of the free one's; an axis found off (a few suite pairs: up to 4 cm) fits
  // worse and the free pose stays. Suite, turntable pairs 45° apart: median 0.122° / 2.74 mm ->
  // 0.075° / 1.40 mm (factor 1.005: 0.117° / 2.74 mm; 1.05: as 1.02).
  double turn_cost_factor = 1.02;
};

}  // namespace plantrec
