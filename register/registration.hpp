// Pairwise registration: one interface over three methods.
//  - icp:      plain point-to-point ICP (PCL) from the identity or a given guess: the baseline.
//  - paper:    the sugarcane paper (Wang, Li, Zhou 2020): NARF keypoints on the range image,
//              FPFH at the keypoints over the whole cloud, SAC-IA, then ICP (all PCL).
//  - gnc-icp:  the default, in stages (register/gnc_icp.cpp): a given guess first (ICP from it;
//              taken when it fits); else hypotheses from every source (register/pose_hypotheses.hpp:
//              FPFH matches + GNC-TLS, gravity-aligned 2-point RANSAC, a turntable sweep, the
//              guess, the identity) ranked by overlap and free space, the best few through
//              coarse ICP, the winner refined by robust point-to-plane ICP on the fine grid;
//              figures and a verdict from the result.
// Clouds are each in their own camera frame (the viewpoint at the origin); the result maps the
// source onto the target (T_target_source), source first as in PCL and Open3D.
#pragma once

#include <optional>
#include <string>

#include "capture/point_cloud.hpp"
#include "capture/turntable_axis.hpp"
#include "register/alignment_quality.hpp"
#include "register/gnc_icp_settings.hpp"
#include "register/registration_result.hpp"

namespace plantrec {

enum class RegistrationMethod { Icp, Paper, GncIcp };
// "icp", "paper", "gnc-icp"; throws std::invalid_argument for other names.
RegistrationMethod registrationMethodFromName(const std::string& name);
const char* registrationMethodName(RegistrationMethod m);

// How to register: the same for every pair of a scan.
struct RegistrationOptions {
  RegistrationMethod method = RegistrationMethod::GncIcp;
  double voxel = 0.01;        // gnc-icp: feature grid and coarse ICP scale, m
  double fine_voxel = 0.004;  // finest ICP scale and the assessment grid, m
  uint64_t seed = 1;
  QualityOptions quality;     // the verdict's thresholds
  GncIcpSettings gnc;         // gnc-icp's tuning numbers
};

// What is known about one pair besides its clouds: it differs from pair to pair.
struct RegistrationInputs {
  std::optional<Eigen::Isometry3d> initial_guess;  // e.g. the previous relative pose, a turntable step
  std::optional<TargetView> target_view;           // enables the free-space test (views of a scan)
  // The world's up direction in each camera's frame (e.g. the floor normal). gnc-icp adds
  // hypotheses that bring the ups together and turn about them (a potted plant is nearly
  // symmetric about its axis; upright rigs differ mostly by a turn about it), and with
  // target_up the turn check (register/turn_constraint.hpp) runs. Default: the image's up (−y),
  // no turn check.
  std::optional<Eigen::Vector3d> source_up, target_up;
  // A fixed camera before a turntable (capture/turntable_axis.hpp): the motion is a turn about
  // this axis; gnc-icp adds the best turns of a sweep to its hypotheses.
  std::optional<TurntableAxis> turntable_axis;
  // A plant standing on the floor, seen from a moving camera: a point on its vertical axis at
  // floor level in each camera's frame (capture/plant_axis.hpp). With both ups the views differ
  // by a turn about that axis, whatever their baseline; gnc-icp sweeps it (the source for views
  // 60–180° apart, whose features rarely match).
  std::optional<Eigen::Vector3d> source_axis_point, target_axis_point;
};

// Never throws for bad geometry: empty, degenerate or unrelated clouds come back with the
// verdict `failed` and a reason. Throws std::invalid_argument for impossible options (grids).
RegistrationResult registerPair(const PointCloud& source, const PointCloud& target, const RegistrationOptions& options,
                                const RegistrationInputs& inputs = {});

// The figures and verdict registerPair would give `T_target_source` (on the fine grid, with the
// free-space and turn checks the inputs allow), without registering: e.g. the true pose of a
// simulated pair beside the one found, to tell a search that missed from a score that misled.
RegistrationResult assessPose(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                              const RegistrationOptions& options, const RegistrationInputs& inputs = {});

}  // namespace plantrec
