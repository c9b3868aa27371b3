// A rigid pose from putative point correspondences, most of them wrong: FGR's tuple test to
// thin the outliers, then graduated non-convexity with a truncated least-squares cost
// (Yang, Antonante, Tzoumas, Carlone 2020), each step a weighted Horn/Umeyama solve.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace plantrec {

struct PointPair {
  Eigen::Vector3d source, target;
};

// Weighted least-squares rigid transform (Umeyama 1991 without scale): argmin Σ w |T s − t|².
Eigen::Isometry3d weightedRigidTransform(const std::vector<PointPair>& pairs, const std::vector<double>& weights);

// Zhou, Park, Koltun 2016 (FGR) tuple test: random triples of correspondences whose three
// pairwise distances agree within `tau` (ratio) in both clouds; returns the indices kept.
std::vector<int> tupleTest(const std::vector<PointPair>& pairs, uint64_t seed, int trials = 3000, double tau = 0.9);

struct RobustPose {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  std::vector<double> weights;
  int inliers = 0;   // weights > 0.5
  int iterations = 0;
};
// GNC-TLS: residuals beyond noise_bound count as outliers; μ grows by 1.4 per step.
RobustPose gncTruncatedLeastSquares(const std::vector<PointPair>& pairs, double noise_bound, int max_iterations = 100);

// Gravity-aligned 2-point RANSAC: when both frames know the up direction (the floor normal, an
// IMU), the pose has 4 degrees of freedom (a turn about up and a translation), so two
// correspondences fix it and a few thousand samples find it at 5 % inliers, where 3-point
// RANSAC would need ~10⁵. Returns up to `keep` distinct hypotheses, the most supported first
// (support: pairs within `inlier_distance`), each refit to its inliers by weightedRigidTransform.
std::vector<Eigen::Isometry3d> gravityAlignedRansac(const std::vector<PointPair>& pairs, const Eigen::Vector3d& source_up,
                                                    const Eigen::Vector3d& target_up, double inlier_distance,
                                                    uint64_t seed, int samples = 3000, int keep = 24);

}  // namespace plantrec
