#include "register/voxel_hash_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace plantrec {

namespace {

// Squared distances from a query to the faces of its voxel (below and above, per axis), so that
// the squared distance to the box of a neighbouring voxel (dx, dy, dz) is the sum over its axes.
struct FaceDistances {
  float lo[3], hi[3];
  FaceDistances(const Eigen::Vector3f& g, int x, int y, int z, float size2) {
    const float f[3] = {g.x() - float(x), g.y() - float(y), g.z() - float(z)};
    for (int a = 0; a < 3; ++a) lo[a] = f[a] * f[a] * size2, hi[a] = (1 - f[a]) * (1 - f[a]) * size2;
  }
  float toNeighbour(int dx, int dy, int dz) const {
    return (dx < 0 ? lo[0] : dx > 0 ? hi[0] : 0.f) + (dy < 0 ? lo[1] : dy > 0 ? hi[1] : 0.f) +
           (dz < 0 ? lo[2] : dz > 0 ? hi[2] : 0.f);
  }
};

}  // namespace

VoxelHashMap::VoxelHashMap(const std::vector<Eigen::Vector3f>& points, double max_distance)
    : max_distance_(max_distance), inv_(float(1.0 / max_distance)) {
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
  sorted_.resize(keyed.size());
  for (size_t b = 0; b < keyed.size();) {
    size_t e = b;
    while (e < keyed.size() && keyed[e].first == keyed[b].first)
      order_[e] = keyed[e].second, sorted_[e] = points[keyed[e].second], ++e;
    cells_.insert(keyed[b].first, uint32_t(begin_.size()));
    begin_.push_back(uint32_t(b));
    b = e;
  }
  begin_.push_back(uint32_t(keyed.size()));
}

int VoxelHashMap::nearest(const Eigen::Vector3f& q, float* d2_out) const {
  const Eigen::Vector3f g = q * inv_;
  const int x = int(std::floor(g.x())), y = int(std::floor(g.y())), z = int(std::floor(g.z()));
  const FaceDistances faces(g, x, y, z, float(max_distance_ * max_distance_));
  float best = float(max_distance_ * max_distance_);
  int best_i = -1;
  auto visit = [&](int dx, int dy, int dz) {
    const uint32_t c = cells_.find(key(x + dx, y + dy, z + dz));
    if (c == FlatHashIndex::kNone) return;
    for (uint32_t k = begin_[c]; k < begin_[c + 1]; ++k) {
      const float d2 = (sorted_[k] - q).squaredNorm();
      if (d2 > best) continue;
      const uint32_t i = order_[k];
      // Ties go to the lower index, so the answer does not depend on the visiting order.
      if (d2 < best || (best_i >= 0 && int(i) < best_i)) best = d2, best_i = int(i);
    }
  };
  visit(0, 0, 0);  // q's own voxel first: its nearest point usually rules out most of the other 26
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        // A voxel whose box is farther than the best point so far cannot hold a nearer one.
        if (faces.toNeighbour(dx, dy, dz) > best * 1.0001f) continue;
        visit(dx, dy, dz);
      }
  if (d2_out) *d2_out = best;
  return best_i;
}

bool VoxelHashMap::hasNeighbour(const Eigen::Vector3f& q) const {
  const Eigen::Vector3f g = q * inv_;
  const int x = int(std::floor(g.x())), y = int(std::floor(g.y())), z = int(std::floor(g.z()));
  const float r2 = float(max_distance_ * max_distance_);
  auto any = [&](int dx, int dy, int dz) {
    const uint32_t c = cells_.find(key(x + dx, y + dy, z + dz));
    if (c == FlatHashIndex::kNone) return false;
    for (uint32_t k = begin_[c]; k < begin_[c + 1]; ++k)
      if ((sorted_[k] - q).squaredNorm() <= r2) return true;
    return false;
  };
  if (any(0, 0, 0)) return true;  // q's own voxel: the likeliest
  // The other 26 unless q is farther from their box than the radius (as in nearest()).
  const FaceDistances faces(g, x, y, z, r2);
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        if (faces.toNeighbour(dx, dy, dz) > r2 * 1.0001f) continue;
        if (any(dx, dy, dz)) return true;
      }
  return false;
}

}  // namespace plantrec
