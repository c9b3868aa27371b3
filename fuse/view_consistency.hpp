// After the pose graph, each view against the views it overlaps: a pair that fits well but is
// wrong (a pot slid round its axis, a plant turned a few degrees) leaves the views' points where
// the other camera saw through — impossible at the right poses. The graph cannot see it when
// the wrong edge is the only one placing a view; the views' depth images can. A view that most
// of its overlapping neighbours contradict this way is left out of the model, not fused.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "capture/point_cloud.hpp"
#include "register/alignment_quality.hpp"

namespace plantrec {

struct ViewConsistencyOptions {
  // Views whose optical axes are closer than this overlap (as loop-closure candidates,
  // LoopClosureOptions::max_angle_deg).
  double max_axis_angle_deg = 50;
  // A pair of views placed by the graph (and refined) contradicts itself when either's points,
  // moved into the other's camera, are seen through at more than this share. Measured on
  // simulated daylight rings (pepper, sugarcane, maize; pairs 30–50° apart) at refined poses
  // within 0.3° / 5 mm of the truth: 0.01–0.124 (thin sugarcane leaves in daylight noise the
  // most; QualityOptions::ok_free_space, 0.12, would leave such views out); a pepper view placed
  // 3.4° / 65 mm off by a pot-dominated pair: 0.20 and 0.22 with its two neighbours. (Measured
  // before the test left out what the other camera sees edge-on, which lowers the right views'
  // figures most: kEdgeOnIncidenceDeg.)
  double max_free_space = 0.15;
  double free_space_margin = QualityOptions{}.free_space_margin;  // m
  size_t sample_points = 2000;  // of each view, evenly spread over its cloud
};

struct ViewDisagreement {
  int view = 0;
  double free_space = 0;  // the lower median over its overlapping neighbours of the pairs' violation
  int neighbours = 0;     // overlapping registered views it was checked against
};

// `clouds` in their camera frames, `views` their depth images (the free-space test's), poses
// from the graph; only `registered` views take part. A view is contradicted when at least half of
// its overlapping pairs exceed the threshold. Returns the views to leave out, worst first: of the
// contradicted views, the one with the most contradicting pairs (then the highest share) goes,
// the others are judged again without it, and so on. A view with no overlapping registered
// neighbour left is not judged.
std::vector<ViewDisagreement> disagreeingViews(const std::vector<const PointCloud*>& clouds, const std::vector<TargetView>& views,
                                               const std::vector<Eigen::Isometry3d>& T_world_cam, const std::vector<bool>& registered,
                                               const ViewConsistencyOptions& options = {});

}  // namespace plantrec
