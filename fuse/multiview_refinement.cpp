#include "fuse/multiview_refinement.hpp"

#include <algorithm>
#include <cmath>

#include "capture/parallel_for.hpp"
#include "capture/preprocess.hpp"
#include "register/point_to_plane_icp.hpp"

namespace plantrec {
namespace {

// The views overlapping view i (by view index): registered, with points, their optical axes
// within max_angle_deg of view i's.
std::vector<uint8_t> viewsOverlapping(size_t i, const std::vector<PointCloud>& grids, const std::vector<Eigen::Isometry3d>& T,
                                      const std::vector<bool>& registered, double max_angle_deg) {
  std::vector<uint8_t> overlaps(grids.size(), 0);
  for (size_t j = 0; j < grids.size(); ++j)
    overlaps[j] = j != i && registered[j] && !grids[j].empty() && opticalAxisAngleDeg(T[i], T[j]) <= max_angle_deg;
  return overlaps;
}

}  // namespace

double opticalAxisAngleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double c = std::clamp(a.rotation().col(2).dot(b.rotation().col(2)), -1.0, 1.0);
  return std::acos(c) * 180 / M_PI;
}

MultiviewRefinementResult refineViewsAgainstModel(const std::vector<const PointCloud*>& clouds,
                                                  const std::vector<Eigen::Isometry3d>& T_world_cam,
                                                  const std::vector<bool>& registered,
                                                  const MultiviewRefinementOptions& o) {
  MultiviewRefinementResult out;
  out.T_world_cam = T_world_cam;
  const size_t n = clouds.size();
  std::vector<PointCloud> grids(n);
  for (size_t i = 0; i < n; ++i)
    if (registered[i] && clouds[i] && clouds[i]->hasNormals()) grids[i] = voxelDownsample(*clouds[i], o.voxel);
  const double max_rad = o.max_correction_deg * M_PI / 180;
  const size_t anchor = size_t(std::find(registered.begin(), registered.end(), true) - registered.begin());
  std::vector<const PointCloud*> placed(n);
  size_t points = 0;
  for (size_t i = 0; i < n; ++i) placed[i] = &grids[i], points += grids[i].size();
  const IcpScale scale{o.voxel, o.max_distance, o.max_iterations};
  for (int round = 0; round < o.rounds; ++round) {
    // Every view against the others' poses of the round before: the views are independent, and
    // one map of them all in the world serves every view's fit.
    const ViewsInWorld world(placed, out.T_world_cam, registered, scale, points / std::max<size_t>(n, 1), n);
    std::vector<Eigen::Isometry3d> next = out.T_world_cam;
    std::vector<char> rejected(n, 0);
    auto refine = [&](size_t i) {
      if (grids[i].empty() || (o.fix_first && i == anchor)) return;
      const std::vector<uint8_t> model = viewsOverlapping(i, grids, out.T_world_cam, registered, o.overlap_max_angle_deg);
      if (world.pointsOf(model) < 3) return;
      // ICP of view i onto the others finds A with A p ≈ q' in view i's frame: T_i ← T_i A.
      const IcpOutcome fit =
          pointToPlaneOntoViews(grids[i], out.T_world_cam[i], world, model, Eigen::Isometry3d::Identity(), scale);
      const Eigen::AngleAxisd rot(fit.T_target_source.rotation());
      if (!fit.T_target_source.matrix().allFinite() || std::abs(rot.angle()) > max_rad ||
          fit.T_target_source.translation().norm() > o.max_correction_m) {
        rejected[i] = 1;
        return;
      }
      next[i] = out.T_world_cam[i] * fit.T_target_source;
    };
    parallelForEach(n, refine, [](int, int) {});
    out.corrections_rejected += int(std::count(rejected.begin(), rejected.end(), 1));
    out.T_world_cam = next;
  }
  return out;
}

}  // namespace plantrec
