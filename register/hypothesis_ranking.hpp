// One ranker for every hypothesis source: how many source points a pose brings near the
// target, discounted by what the target camera saw through. Internal to register/.
#pragma once

#include <vector>

#include "capture/point_cloud.hpp"
#include "register/alignment_quality.hpp"
#include "register/pose_hypotheses.hpp"
#include "register/voxel_hash_map.hpp"

namespace plantrec {

class OverlapScore {
 public:
  // Points within `radius` of a target point count; `free_space` (optional, outlives this) the
  // target camera's test.
  OverlapScore(const PointCloud& target, double radius, const FreeSpaceTest* free_space);
  // n_near · (1 − v)², v the share of the moved points the target camera saw through: a pose
  // that puts points where the camera saw empty space loses faster than it gains.
  double operator()(const PointCloud& source, const Eigen::Isometry3d& T_target_source) const;

 private:
  VoxelHashMap near_;
  const FreeSpaceTest* free_space_;
};

// Indices into `hypotheses`, best first: every one scored with `coarse_source` (a coarser grid,
// fewer points), then the best `rescored` again with `source`, which orders those. Ties keep the
// order the hypotheses came in.
std::vector<size_t> rankHypotheses(const std::vector<PoseHypothesis>& hypotheses, const OverlapScore& score,
                                   const PointCloud& coarse_source, const PointCloud& source, size_t rescored);

}  // namespace plantrec
