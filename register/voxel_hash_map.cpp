#include "register/voxel_hash_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace plantrec {

VoxelHashMap::VoxelHashMap(const std::vector<Eigen::Vector3f>& points, double max_distance)
    : points_(points), max_distance_(max_distance), inv_(float(1.0 / max_distance)) {
  if (!(max_distance > 0)) throw std::invalid_argument("VoxelHashMap: the search radius must be positive");
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  keyed.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    keyed.emplace_back(key(int(std::floor(p.x() * inv_)), int(std::floor(p.y() * inv_)), int(std::floor(p.z() * inv_))),
                       uint32_t(i));
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(keyed.size());
  for (size_t b = 0; b < keyed.size();) {
    size_t e = b;
    while (e < keyed.size() && keyed[e].first == keyed[b].first) order_[e] = keyed[e].second, ++e;
    cells_.insert(keyed[b].first, uint32_t(begin_.size()));
    begin_.push_back(uint32_t(b));
    b = e;
  }
  begin_.push_back(uint32_t(keyed.size()));
}

int VoxelHashMap::nearest(const Eigen::Vector3f& q, float* d2_out) const {
  const int x = int(std::floor(q.x() * inv_)), y = int(std::floor(q.y() * inv_)), z = int(std::floor(q.z() * inv_));
  float best = float(max_distance_ * max_distance_);
  int best_i = -1;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const uint32_t c = cells_.find(key(x + dx, y + dy, z + dz));
        if (c == FlatHashIndex::kNone) continue;
        for (uint32_t k = begin_[c]; k < begin_[c + 1]; ++k) {
          const uint32_t i = order_[k];
          const float d2 = (points_[i] - q).squaredNorm();
          // Ties go to the lower index, so the answer does not depend on the visiting order.
          if (d2 < best || (d2 == best && best_i >= 0 && int(i) < best_i)) best = d2, best_i = int(i);
        }
      }
  if (d2_out) *d2_out = best;
  return best_i;
}

}  // namespace plantrec
