// Plant segmentation in cluttered recordings: dominant plane removal and the central cluster.
#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <limits>

#include "capture/pcl_bridge.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {

PlaneRemovalResult removeDominantPlane(const PointCloud& cloud, double distance, double min_share,
                                       int iterations) {
  PlaneRemovalResult result;
  const PointCloud finite = cloud.finitePoints();
  result.remaining = finite;
  if (finite.size() < 3) return result;
  pcl::SACSegmentation<pcl::PointXYZ> seg;  // PCL seeds its sampler with a fixed value
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(distance);
  seg.setMaxIterations(iterations);
  seg.setInputCloud(detail::toPclXYZ(finite));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coeffs;
  seg.segment(inliers, coeffs);
  if (inliers.indices.size() < min_share * finite.size() || coeffs.values.size() != 4) return result;
  std::vector<char> is_plane(finite.size(), 0);
  for (int i : inliers.indices) is_plane[size_t(i)] = 1;
  std::vector<size_t> keep;
  for (size_t i = 0; i < finite.size(); ++i)
    if (!is_plane[i]) keep.push_back(i);
  result.remaining = finite.select(keep);
  result.plane = Eigen::Vector4f(coeffs.values[0], coeffs.values[1], coeffs.values[2], coeffs.values[3]);
  result.removed = inliers.indices.size();
  return result;
}

PointCloud keepCentralCluster(const PointCloud& cloud, double tolerance, std::optional<Eigen::Vector3f> centre,
                              int min_points) {
  const PointCloud finite = cloud.finitePoints();
  if (finite.empty()) return finite;
  if (!centre) {
    Eigen::Vector3f median;
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<float> v;
      v.reserve(finite.size());
      for (const auto& p : finite.points) v.push_back(p[axis]);
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      median[axis] = v[v.size() / 2];
    }
    centre = median;
  }
  auto pcl_cloud = detail::toPclXYZ(finite);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(pcl_cloud);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance);
  ec.setMinClusterSize(std::max(1, min_points));
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(pcl_cloud);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  if (clusters.empty()) return PointCloud{};
  size_t best = 0;
  float best_dist = std::numeric_limits<float>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (int i : clusters[c].indices) mean += finite.points[size_t(i)];
    mean /= float(clusters[c].indices.size());
    const float d = (mean - *centre).norm();
    if (d < best_dist) best_dist = d, best = c;
  }
  std::vector<size_t> keep(clusters[best].indices.begin(), clusters[best].indices.end());
  std::sort(keep.begin(), keep.end());
  return finite.select(keep);
}

}  // namespace plantrec
