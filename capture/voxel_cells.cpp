#include "capture/voxel_cells.hpp"

#include <algorithm>
#include <cmath>

namespace plantrec {

VoxelCells::VoxelCells(const std::vector<Eigen::Vector3f>& points, float inverse_size) : inv(inverse_size) {
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  std::vector<Eigen::Vector3i> voxel_of(points.size());
  keyed.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const Eigen::Vector3i v = voxelOf(points[i]);
    voxel_of[i] = v;
    keyed.emplace_back(packVoxelKey(v.x(), v.y(), v.z()), uint32_t(i));
  }
  std::sort(keyed.begin(), keyed.end());
  order.resize(keyed.size());
  sorted.resize(keyed.size());
  for (size_t b = 0; b < keyed.size();) {
    index.insert(keyed[b].first, uint32_t(begin.size()));
    voxels.push_back(voxel_of[keyed[b].second]);
    begin.push_back(uint32_t(b));
    for (const uint64_t k = keyed[b].first; b < keyed.size() && keyed[b].first == k; ++b)
      order[b] = keyed[b].second, sorted[b] = points[keyed[b].second];
  }
  begin.push_back(uint32_t(keyed.size()));
}

}  // namespace plantrec
