// The sources of gnc-icp's pose hypotheses, one function each. Each returns its hypotheses
// tagged with where they came from; register/hypothesis_ranking.hpp orders them all on the
// same terms, so a new way of proposing a pose is one more function here. Internal to register/.
#pragma once

#include <functional>
#include <vector>

#include "capture/point_cloud.hpp"
#include "register/gnc_icp_settings.hpp"
#include "register/registration_result.hpp"
#include "register/robust_pose.hpp"

namespace plantrec {

struct PoseHypothesis {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  HypothesisSource source = HypothesisSource::Identity;
};

// Mutual nearest FPFH matches (radius fpfh_radius_in_voxels) between two clouds on the voxel
// grid, with normals, as point pairs: the putative correspondences of the feature and gravity
// sources. Empty when either cloud has fewer than min_points_for_features points.
std::vector<PointPair> featureMatches(const PointCloud& source, const PointCloud& target, double voxel,
                                      const GncIcpSettings& s);

// FGR's tuple test over the matches, then GNC-TLS (register/robust_pose.hpp): none or one.
std::vector<PoseHypothesis> robustFeatureHypotheses(const std::vector<PointPair>& matches, double voxel, uint64_t seed,
                                                    const GncIcpSettings& s);

// The 4-DOF gravity-aligned 2-point RANSAC over the matches (both ups in their own frames).
std::vector<PoseHypothesis> gravityHypotheses(const std::vector<PointPair>& matches, const Eigen::Vector3d& source_up,
                                              const Eigen::Vector3d& target_up, double voxel, uint64_t seed,
                                              const GncIcpSettings& s);

// A one-parameter family of poses: the turn by an angle (rad) about an axis.
using TurnFamily = std::function<Eigen::Isometry3d(double angle)>;

// The turns about a plant standing on the floor, seen by two cameras: the source's up and axis
// point (capture/plant_axis.hpp) brought onto the target's, then turned by the angle about the
// target's axis: p' = a_t + R(u_t, θ) R(u_s → u_t) (p − a_s).
TurnFamily plantAxisTurns(const Eigen::Vector3d& source_up, const Eigen::Vector3d& source_axis_point,
                          const Eigen::Vector3d& target_up, const Eigen::Vector3d& target_axis_point);

// The turns of a family that score best: `score` over a sweep of `step_deg`, its sweep_peaks
// highest local maxima at least sweep_peak_separation_deg apart, tagged `source` (a turntable's
// axis: AxisSweep; a plant's: PlantAxisSweep).
std::vector<PoseHypothesis> axisSweepHypotheses(const TurnFamily& turn,
                                                const std::function<double(const Eigen::Isometry3d&)>& score,
                                                double step_deg, const GncIcpSettings& s, HypothesisSource source);

}  // namespace plantrec
