// Voxel-grid downsampling. Written here rather than with pcl::VoxelGrid because PCL's grid
// indexes voxels with 32-bit integers and refuses millimetre voxels over a metre-scale scene
// ("Leaf size is too small ... Integer indices would overflow"), which is exactly our case.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "capture/flat_hash_index.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {
namespace {

// 21 bits per axis, offset (not wrapped as packVoxelKey, capture/flat_hash_index.hpp, is): the
// downsampled voxels come out in key order, and an offset key orders them as their coordinates
// (x, then y, then z), which the output's point order — and every result downstream — keeps.
// Coordinates beyond ±2²⁰ voxels (±2 km at 2 mm) clamp to the edge cells.
uint64_t sortableVoxelKey(const Eigen::Vector3f& p, float inv) {
  constexpr int64_t kOffset = 1 << 20;
  auto q = [&](float x) { return uint64_t(std::clamp<int64_t>(int64_t(std::floor(x * inv)) + kOffset, 0, (1 << 21) - 1)); };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

}  // namespace

PointCloud voxelDownsample(const PointCloud& cloud, double voxel_size) {
  if (!(voxel_size > 0)) throw std::invalid_argument("voxelDownsample: voxel size must be positive");
  const float inv = float(1.0 / voxel_size);
  const bool n = cloud.hasNormals(), c = cloud.hasColors();
  // Sums per voxel in input order (one hash pass, no sort of the points); the voxels then come
  // out in key order: the same cloud whatever the thread count or the input's memory layout.
  struct Sums {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero(), c = Eigen::Vector3d::Zero();
    uint32_t count = 0, first = 0;
  };
  FlatHashIndex index;
  index.reserve(cloud.size() / 4 + 16);
  std::vector<uint64_t> keys;
  std::vector<Sums> sums;
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    const uint64_t key = sortableVoxelKey(cloud.points[i], inv);
    const uint32_t v = index.insert(key, uint32_t(sums.size()));
    if (v == sums.size()) keys.push_back(key), sums.emplace_back(), sums.back().first = uint32_t(i);
    Sums& s = sums[v];
    s.p += cloud.points[i].cast<double>();
    if (n) s.n += cloud.normals[i].cast<double>();
    if (c) s.c += Eigen::Vector3d(cloud.colors[i].r, cloud.colors[i].g, cloud.colors[i].b);
    ++s.count;
  }
  std::vector<uint32_t> order(sums.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  PointCloud out;
  out.points.reserve(sums.size());
  for (uint32_t v : order) {
    const Sums& s = sums[v];
    const double cnt = double(s.count);
    out.points.push_back((s.p / cnt).cast<float>());
    if (n) out.normals.push_back(s.n.norm() > 0 ? Eigen::Vector3f(s.n.normalized().cast<float>()) : cloud.normals[s.first]);
    if (c) {
      const Eigen::Vector3d m = s.c / cnt;
      out.colors.push_back({uint8_t(std::lround(m.x())), uint8_t(std::lround(m.y())), uint8_t(std::lround(m.z()))});
    }
  }
  return out;
}

}  // namespace plantrec
