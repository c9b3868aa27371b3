// How good an alignment is, from the clouds alone: overlap, inlier ratio over the overlap,
// RMSE, normal agreement, the information matrix, and a verdict from them.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>

#include "capture/camera.hpp"

#include "capture/point_cloud.hpp"
#include "register/registration_result.hpp"

namespace plantrec {

struct QualityOptions {
  double inlier_distance = 0.006;   // m: a source point this close to the target is an inlier
  double overlap_distance = 0.03;   // m: a source point this close is in the overlap
  // Verdict thresholds.
  double ok_inlier_ratio = 0.6, min_inlier_ratio = 0.35;
  double ok_overlap = 0.15, min_overlap = 0.05;
  double ok_normal_agreement = 0.7, min_normal_agreement = 0.5;
  double normal_agreement_deg = 30;  // an inlier's normals agree within this (unoriented)
  size_t min_inliers = 60;
  double free_space_margin = 0.03;  // m: the target's depth this far behind a point = seen through
  double ok_free_space = 0.12, max_free_space = 0.25;
  // λ_min / λ_max of the information matrix below these: degenerate (failed: a plane, a line)
  // or weakly constrained (uncertain).
  double degenerate_eigen_ratio = 1e-9, weak_eigen_ratio = 1e-4;
  // The turn-about-the-vertical check (register/turn_constraint.hpp), where the up is known.
  // Measured at the true poses of simulated neighbouring views 30–90° apart (8–12-view rings;
  // indoor, 2x noise, greenhouse daylight): sugarcane and maize pairs lose 0.32–0.78 of their
  // inliers under a 10° turn about the freest vertical; pot-dominated peppers −0.01–0.12 — and
  // register 0.4–17° off, with every other figure as good as at the truth. With the axis at the
  // plant's (the floor known), pairs 30° and 60° apart (daylight, 13 twelve-view scans: peppers
  // from 0.85 m and 1.3 m in the greenhouse and among clutter, sugarcane and maize): of 33 called
  // ok at 0.20–0.30, 23 were off by more than 1° / 5 mm (peppers seen from above: 0.4–1.8°,
  // 5–27 mm); but right sugarcane pairs of the indoor two-ring orbit lie there too (0.21, 0.25:
  // a line at 0.3 left a view of it out), so the line stays at 0.2.
  double turn_probe_deg = 10;
  double min_turn_sharpness = 0.2;
};

// The target's own depth image, for the free-space test (the target cloud is in this camera's
// frame). Without it, alignments are judged on overlap and inliers alone.
struct TargetView {
  CameraIntrinsics intrinsics;
  cv::Mat depth;  // CV_16UC1
  double depth_scale = 1000;
  double range_offset = 0;  // m along each ray (Scan::range_offset)
};

// RegistrationResult::stability of points with normals (-1 for fewer than 6).
double pointToPlaneStability(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals);

// The incidence past which the free-space test does not count a point (below). A ToF return's
// amplitude falls as cos θ (a Lambertian surface) and one pixel's footprint spans tan θ pixel
// widths of depth: at 75° a quarter of the face-on signal, spread over 3.7 pixel widths (1.3 cm
// at 1.3 m), where a Kinect v2's noise and mixed-pixel filters drop or move the pixel.
// Measured on three right daylight-greenhouse sugarcane pairs 90° apart at the true pose: of the
// points the target saw through, 50-62 % face it beyond 80°, 73-89 % beyond 70°; a wrong pose
// turns surfaces at random, and only cos(75°) ≈ 26 % of them point that far away.
inline constexpr double kEdgeOnIncidenceDeg = 75;

// The free-space test: a point (in the target camera's frame) violates it when the target
// camera saw through it: its pixel and the pixels next to it all measured a depth more than
// `margin` behind the point (one pixel of slack for noisy edges), or its pixel measured
// nothing far (5 px) from any measurement (it looked into empty space).
// With normals, a point on a surface the target camera sees edge-on (incidence beyond
// kEdgeOnIncidenceDeg) says nothing: a time-of-flight pixel there returns too weak a signal,
// mixed over too much depth, to be measured, so the camera "sees through" a surface that is
// there (thin leaves turned away from it, the rim of a stalk).
// The cloud's normals turned by T, as FreeSpaceTest::violation takes them with the moved points
// (empty without normals).
std::vector<Eigen::Vector3f> rotatedNormals(const PointCloud& cloud, const Eigen::Isometry3f& T);

class FreeSpaceTest {
 public:
  FreeSpaceTest(const TargetView& view, double margin);
  // Share of the points that violate it, among those whose pixel says anything; -1 if none does.
  // `normals_in_target` (empty, or one per point) leaves out the points seen edge-on.
  double violation(const std::vector<Eigen::Vector3f>& points_in_target,
                   const std::vector<Eigen::Vector3f>& normals_in_target = {}) const;

 private:
  const TargetView& view_;
  double margin_;
  cv::Mat near_measured_;  // pixels within 5 px of a measurement: zeros there are dropouts
  cv::Mat nearest_depth_;  // the nearest valid depth within 1 px (0: none): edges are uncertain by a pixel
};

// An `uncertain` verdict whose every doubt is one that sensor noise alone brings (fewer
// coinciding points, noisier normals) while overlap, free space, geometry and the turn passed:
// such results are usually right at twice the Kinect's noise, and callers (the pose graph) may
// use them.
bool uncertainOnlyThroughNoise(const RegistrationResult& r);

// `ok`, or uncertain only through noise: a result the guess path and the pose graph take.
inline bool usableVerdict(const RegistrationResult& r) { return r.verdict == Verdict::Ok || uncertainOnlyThroughNoise(r); }

// Fills every figure of `result` but the transform, method and times, for the source (its
// own frame) moved by result.T_target_source onto the target. Both with normals. A caller
// that assesses several results against one view may pass the view's FreeSpaceTest, built
// once with options.free_space_margin.
void assessAlignment(const PointCloud& source, const PointCloud& target, const QualityOptions& options,
                     RegistrationResult& result, const TargetView* view = nullptr,
                     const FreeSpaceTest* free_space = nullptr);

// Open3D's information matrix of point-to-point correspondences: Σ Gᵀ G with
// G = [−[q]ₓ | I] at each inlier target point q, in (rotation, translation) order.
Eigen::Matrix<double, 6, 6> informationMatrix(const std::vector<Eigen::Vector3f>& inlier_targets);

}  // namespace plantrec
