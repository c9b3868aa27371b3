// Voxel-grid downsampling. Written here rather than with pcl::VoxelGrid because PCL's grid
// indexes voxels with 32-bit integers and refuses millimetre voxels over a metre-scale scene
// ("Leaf size is too small ... Integer indices would overflow"), which is exactly our case.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "capture/preprocess.hpp"

namespace plantrec {
namespace {

// 21 bits per axis, offset so that negative voxel coordinates pack too.
uint64_t voxelKey(const Eigen::Vector3f& p, float inv) {
  constexpr int64_t kOffset = 1 << 20;
  auto q = [&](float x) { return uint64_t(std::clamp<int64_t>(int64_t(std::floor(x * inv)) + kOffset, 0, (1 << 21) - 1)); };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

}  // namespace

PointCloud voxelDownsample(const PointCloud& cloud, double voxel_size) {
  if (!(voxel_size > 0)) throw std::invalid_argument("voxelDownsample: voxel size must be positive");
  const float inv = float(1.0 / voxel_size);
  std::vector<std::pair<uint64_t, uint32_t>> keyed;
  keyed.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points[i].allFinite()) keyed.emplace_back(voxelKey(cloud.points[i], inv), uint32_t(i));
  std::sort(keyed.begin(), keyed.end());  // (key, index): a total order, so deterministic
  PointCloud out;
  const bool n = cloud.hasNormals(), c = cloud.hasColors();
  for (size_t b = 0; b < keyed.size();) {
    size_t e = b;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), nsum = Eigen::Vector3d::Zero(), csum = Eigen::Vector3d::Zero();
    for (; e < keyed.size() && keyed[e].first == keyed[b].first; ++e) {
      const uint32_t i = keyed[e].second;
      sum += cloud.points[i].cast<double>();
      if (n) nsum += cloud.normals[i].cast<double>();
      if (c) csum += Eigen::Vector3d(cloud.colors[i].r, cloud.colors[i].g, cloud.colors[i].b);
    }
    const double cnt = double(e - b);
    out.points.push_back((sum / cnt).cast<float>());
    if (n) out.normals.push_back(nsum.norm() > 0 ? Eigen::Vector3f((nsum.normalized()).cast<float>())
                                                 : cloud.normals[keyed[b].second]);
    if (c) {
      const Eigen::Vector3d m = csum / cnt;
      out.colors.push_back({uint8_t(std::lround(m.x())), uint8_t(std::lround(m.y())), uint8_t(std::lround(m.z()))});
    }
    b = e;
  }
  return out;
}

}  // namespace plantrec
