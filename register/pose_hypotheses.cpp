#include "register/pose_hypotheses.hpp"

#include <algorithm>
#include <cmath>

#include "register/fpfh.hpp"
#include "register/fpfh_matching.hpp"

namespace plantrec {

std::vector<PointPair> featureMatches(const PointCloud& source, const PointCloud& target, double voxel,
                                      const GncIcpSettings& s) {
  std::vector<PointPair> pairs;
  if (source.size() < s.min_points_for_features || target.size() < s.min_points_for_features) return pairs;
  const double radius = s.fpfh_radius_in_voxels * voxel;
  const auto fs = fpfhFeatures(source, radius), ft = fpfhFeatures(target, radius);
  for (const auto& [i, j] : matchFeatures(fs, ft, FeatureMatching::Mutual))
    pairs.push_back({source.points[size_t(i)].cast<double>(), target.points[size_t(j)].cast<double>()});
  return pairs;
}

std::vector<PoseHypothesis> robustFeatureHypotheses(const std::vector<PointPair>& matches, double voxel, uint64_t seed,
                                                    const GncIcpSettings& s) {
  if (matches.empty()) return {};
  std::vector<PointPair> consistent;
  for (int k : tupleTest(matches, seed)) consistent.push_back(matches[size_t(k)]);
  const RobustPose pose = gncTruncatedLeastSquares(consistent, s.gnc_noise_bound_in_voxels * voxel);
  if (pose.inliers < s.gnc_min_inliers) return {};
  return {{pose.T_target_source, HypothesisSource::FeatureMatches}};
}

std::vector<PoseHypothesis> gravityHypotheses(const std::vector<PointPair>& matches, const Eigen::Vector3d& source_up,
                                              const Eigen::Vector3d& target_up, double voxel, uint64_t seed,
                                              const GncIcpSettings& s) {
  std::vector<PoseHypothesis> out;
  for (const auto& T : gravityAlignedRansac(matches, source_up, target_up, s.gravity_inlier_in_voxels * voxel, seed))
    out.push_back({T, HypothesisSource::GravityRansac});
  return out;
}

TurnFamily plantAxisTurns(const Eigen::Vector3d& source_up, const Eigen::Vector3d& source_axis_point,
                          const Eigen::Vector3d& target_up, const Eigen::Vector3d& target_axis_point) {
  const Eigen::Vector3d ut = target_up.normalized();
  const Eigen::Matrix3d align = Eigen::Quaterniond::FromTwoVectors(source_up.normalized(), ut).toRotationMatrix();
  return [=](double angle) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(angle, ut).toRotationMatrix() * align;
    T.translation() = target_axis_point - T.linear() * source_axis_point;
    return T;
  };
}

std::vector<PoseHypothesis> axisSweepHypotheses(const TurnFamily& turn,
                                                const std::function<double(const Eigen::Isometry3d&)>& score,
                                                double step_deg, const GncIcpSettings& s, HypothesisSource source) {
  const int steps = std::max(1, int(std::lround(360 / step_deg)));
  auto angle = [&](int k) { return k * step_deg * M_PI / 180; };
  std::vector<double> sweep(static_cast<size_t>(steps));
  for (int k = 0; k < steps; ++k) sweep[size_t(k)] = score(turn(angle(k)));
  std::vector<std::pair<double, int>> peaks;  // (−score, step): local maxima, best first
  for (int k = 0; k < steps; ++k) {
    const double here = sweep[size_t(k)];
    if (here >= sweep[size_t((k + steps - 1) % steps)] && here >= sweep[size_t((k + 1) % steps)]) peaks.emplace_back(-here, k);
  }
  std::sort(peaks.begin(), peaks.end());
  const double separation = s.sweep_peak_separation_deg / step_deg;  // in steps
  std::vector<int> taken;
  std::vector<PoseHypothesis> out;
  for (const auto& peak : peaks) {
    if (int(taken.size()) == s.sweep_peaks) break;
    const int k = peak.second;
    auto near = [&](int t) { return std::min(std::abs(t - k), steps - std::abs(t - k)) < separation; };
    if (std::any_of(taken.begin(), taken.end(), near)) continue;
    taken.push_back(k);
    out.push_back({turn(angle(k)), source});
  }
  return out;
}

}  // namespace plantrec
