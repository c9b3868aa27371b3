#include "capture/preprocess.hpp"

namespace plantrec {

PointCloud cropBox(const PointCloud& cloud, const Eigen::AlignedBox3f& box,
                   const Eigen::Isometry3d& T_box_cloud) {
  const Eigen::Isometry3f T = T_box_cloud.cast<float>();
  std::vector<size_t> keep;
  keep.reserve(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points[i].allFinite() && box.contains(T * cloud.points[i])) keep.push_back(i);
  return cloud.select(keep);
}

}  // namespace plantrec
