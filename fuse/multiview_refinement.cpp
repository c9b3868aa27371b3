#include "fuse/multiview_refinement.hpp"

#include <algorithm>
#include <cmath>

#include "capture/parallel_for.hpp"
#include "capture/preprocess.hpp"
#include "register/point_to_plane_icp.hpp"

namespace plantrec {
namespace {

// The views overlapping view i, in view i's camera frame (q' = T_i⁻¹ T_j q, normals rotated).
PointCloud modelAround(size_t i, const std::vector<PointCloud>& grids, const std::vector<Eigen::Isometry3d>& T,
                       const std::vector<bool>& registered, double max_angle_deg) {
  PointCloud model;
  for (size_t j = 0; j < grids.size(); ++j) {
    if (j == i || !registered[j] || opticalAxisAngleDeg(T[i], T[j]) > max_angle_deg) continue;
    const Eigen::Isometry3f T_ij = (T[i].inverse() * T[j]).cast<float>();
    const Eigen::Matrix3f R = T_ij.linear();
    for (size_t k = 0; k < grids[j].size(); ++k) {
      model.points.push_back(T_ij * grids[j].points[k]);
      model.normals.push_back(R * grids[j].normals[k]);
    }
  }
  return model;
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
  for (int round = 0; round < o.rounds; ++round) {
    // Every view against the others' poses of the round before: the views are independent.
    std::vector<Eigen::Isometry3d> next = out.T_world_cam;
    std::vector<char> rejected(n, 0);
    auto refine = [&](size_t i) {
      if (grids[i].empty() || (o.fix_first && i == anchor)) return;
      const PointCloud model = modelAround(i, grids, out.T_world_cam, registered, o.overlap_max_angle_deg);
      if (model.size() < 3) return;
      // ICP of view i onto the model finds A with A p ≈ q' in view i's frame: T_i ← T_i A.
      const IcpOutcome fit = pointToPlaneScale(grids[i], model, Eigen::Isometry3d::Identity(),
                                               IcpScale{o.voxel, o.max_distance, o.max_iterations});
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
