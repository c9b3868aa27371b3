#include "register/hypothesis_ranking.hpp"

#include <algorithm>
#include <limits>

namespace plantrec {

OverlapScore::OverlapScore(const PointCloud& target, double radius, const FreeSpaceTest* free_space)
    // Every hypothesis and every step of a sweep is scored: many queries per target point.
    : near_(target.points, radius, std::numeric_limits<size_t>::max()), free_space_(free_space) {}

double OverlapScore::operator()(const PointCloud& source, const Eigen::Isometry3d& T_target_source) const {
  const Eigen::Isometry3f T = T_target_source.cast<float>();
  std::vector<Eigen::Vector3f> moved(source.size());
  size_t near = 0;
  for (size_t i = 0; i < source.size(); ++i) moved[i] = T * source.points[i], near += near_.hasNeighbour(moved[i]);
  const double v = free_space_ ? std::max(0.0, free_space_->violation(moved, rotatedNormals(source, T))) : 0.0;
  return double(near) * (1.0 - v) * (1.0 - v);
}

std::vector<size_t> rankHypotheses(const std::vector<PoseHypothesis>& hypotheses, const OverlapScore& score,
                                   const PointCloud& coarse_source, const PointCloud& source, size_t rescored) {
  std::vector<std::pair<double, size_t>> ranked;  // (−score, index)
  for (size_t i = 0; i < hypotheses.size(); ++i) ranked.emplace_back(-score(coarse_source, hypotheses[i].T_target_source), i);
  std::stable_sort(ranked.begin(), ranked.end());
  const size_t n = std::min(rescored, ranked.size());
  for (size_t k = 0; k < n; ++k) ranked[k].first = -score(source, hypotheses[ranked[k].second].T_target_source);
  std::stable_sort(ranked.begin(), ranked.begin() + long(n));
  std::vector<size_t> order;
  for (const auto& r : ranked) order.push_back(r.second);
  return order;
}

}  // namespace plantrec
