// Which pairs a reconstruction registers beyond the frame order, and how the odometry's chains
// join. Odometry registers each view to the one before it; a failed step with nothing to guess
// from starts a new chain, whose poses say nothing about the old one's. Loop closures pair views
// that look alike (their optical axes close, within a chain) and, for the wide baselines most
// people scan a plant with (4–8 views around a pot), views further apart or in other chains where
// both views know where the plant stands (register/: the sweep about its axis registers them).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <vector>

#include "fuse/pose_graph.hpp"

namespace plantrec {

struct LoopClosureOptions {
  double max_angle_deg = 50;  // between the optical axes
  int per_view = 3;           // of those, the nearest
  // A view in fewer than `min_per_view` pairs within max_angle_deg (either side) takes the
  // nearest further ones, up to `wide_max_angle_deg`, where both views can be swept about the
  // plant's axis. A ring of 4 views 90 degrees apart then has all six pairs — four triangles for the
  // cycle check, where its chain alone had none, and a second path between any two views.
  // Capture bench, 4-view daylight rings (18 scans): registered views off by more than
  // 1 deg / 5 mm 11 -> 2.
  // Only on scans of at most `wide_max_views` views: 4–8 views is how most people scan a plant;
  // on the bench's 12-view daylight rings the wide pairs cost 2–3x the time (sugarcane 6.5 -> 18 s)
  // and bought nothing (worst view 3.4–5.0 mm either way; the pepper's third view came 13 mm off).
  int min_per_view = 2;
  double wide_max_angle_deg = 180;
  size_t wide_max_views = 8;
};

// The odometry's poses (chained along the frame order) and which chain placed each view (a
// chain's id is its first view).
struct OdometryChains {
  std::vector<Eigen::Isometry3d> T_world_cam;
  std::vector<size_t> chain;
};

struct LoopCandidate {
  size_t source = 0, target = 0;  // target < source
  std::optional<Eigen::Isometry3d> guess;  // T_target_source from the odometry, within a chain
};

// Per view, against earlier views other than its odometry neighbour: those within max_angle_deg
// (its chain's, nearest first, per_view at most); then, for each view in fewer than min_per_view
// of these pairs (either side), where both views are `sweepable`, its chain's further views by
// angle and other chains' views by frame distance (across chains the poses do not say which way
// a view looks; neighbours in the frame order usually look alike).
std::vector<LoopCandidate> loopClosureCandidates(const OdometryChains& od, const std::vector<bool>& sweepable,
                                                 const LoopClosureOptions& o = {});

// The chains joined where a `usable` edge links two: the later chain (the higher first view)
// moved rigidly onto the earlier one as the edge says, in edge order. The pose graph starts from
// these poses: from a chain's own arbitrary start, a correct edge across would look wrong to its
// pruning.
std::vector<Eigen::Isometry3d> joinChains(OdometryChains od, const std::vector<PoseGraphEdge>& edges,
                                          const std::vector<bool>& usable);

}  // namespace plantrec
