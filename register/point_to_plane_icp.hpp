// Robust point-to-plane ICP at one scale: Gauss–Newton on r = n_q · (T p − q) with a
// Geman–McClure kernel, correspondences by a voxel hash within the scale's radius. gnc-icp runs
// it coarse to fine on grids it builds once; multiview refinement fits each view onto the
// others placed in the world (ViewsInWorld), one map for all of them.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "capture/point_cloud.hpp"
#include "register/voxel_hash_map.hpp"

namespace plantrec {

struct IcpScale {
  double voxel = 0.01;         // the grid both clouds were downsampled to, m
  double max_distance = 0.03;  // correspondence radius, m
  int max_iterations = 30;
};

struct IcpOutcome {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  int iterations = 0;
  size_t correspondences = 0;  // at the last iteration
};

// A target cloud (with normals) and its neighbour map for one scale's radius, built once for
// several fits from different starts (the coarse refinement of each hypothesis); `fits` of
// sources of about `source_points` each. The cloud must outlive it.
class IcpTarget {
 public:
  IcpTarget(const PointCloud& target, const IcpScale& scale, size_t source_points, size_t fits = 1);
  const PointCloud& cloud() const { return cloud_; }
  const VoxelHashMap& map() const { return map_; }
  double maxDistance() const { return max_distance_; }

 private:
  const PointCloud& cloud_;
  double max_distance_;
  VoxelHashMap map_;
};

// Several views (with normals) placed in one frame, the world, each point labelled with its
// view: one map for the fits of every view onto the views that overlap it (multiview
// refinement), where a model per view would be built once per view. `use[j]`: whether view j
// is placed; `fits` fits of about `source_points` each will ask it.
class ViewsInWorld {
 public:
  ViewsInWorld(const std::vector<const PointCloud*>& views, const std::vector<Eigen::Isometry3d>& T_world_view,
               const std::vector<bool>& use, const IcpScale& scale, size_t source_points, size_t fits);
  const PointCloud& cloud() const { return cloud_; }
  const VoxelHashMap& map() const { return map_; }
  double maxDistance() const { return max_distance_; }
  // Points of the views `allowed` (one flag per view, by view index; throws std::invalid_argument
  // for another length).
  size_t pointsOf(const std::vector<uint8_t>& allowed) const;

 private:
  std::vector<uint32_t> label_;      // filled with cloud_ (declared first: constructed first)
  std::vector<size_t> view_points_;
  PointCloud cloud_;
  double max_distance_;
  VoxelHashMap map_;
};

// The fit of a view onto the views `allowed` (by view index) of `world`, in the view's own
// frame: `source` in its camera frame, T_world_source its pose; returns the correction A (from
// `initial`) with T_world_source A the refined pose. The same fit as pointToPlaneScale onto a
// model of those views moved into the view's frame (up to the rounding of moving them twice).
IcpOutcome pointToPlaneOntoViews(const PointCloud& source, const Eigen::Isometry3d& T_world_source, const ViewsInWorld& world,
                                 const std::vector<uint8_t>& allowed, const Eigen::Isometry3d& initial, const IcpScale& scale);

// Refines `initial` on already downsampled clouds (target with normals). Deterministic whatever
// the thread count (sums are taken block by block in a fixed order).
IcpOutcome pointToPlaneScale(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                             const IcpScale& scale);
// The same onto a prepared target (built for scale.max_distance): the same answer.
IcpOutcome pointToPlaneScale(const PointCloud& source, const IcpTarget& target, const Eigen::Isometry3d& initial,
                             const IcpScale& scale);

// The same robust point-to-plane fit with one degree of freedom: the turn θ about a known axis
// (point a, unit direction ω), p' = R_ω(θ) (p − a) + a, as a turntable moves the plant before
// a fixed camera. Gauss–Newton on θ with ∂p'/∂θ = ω × (p' − a).
IcpOutcome pointToPlaneAboutAxis(const PointCloud& source, const PointCloud& target, const Eigen::Vector3d& axis_point,
                                 const Eigen::Vector3d& axis_direction, double initial_angle, const IcpScale& scale,
                                 double* angle_out = nullptr);

// The robust cost of a pose at a scale: the mean over the source of the Geman–McClure ρ(r) =
// r² / (σ² + r²) of its point-to-plane residual (σ = max_distance / 3), 1 for a point without a
// correspondence. Lets two poses found differently be compared on the same terms.
double pointToPlaneCost(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                        const IcpScale& scale);

}  // namespace plantrec
