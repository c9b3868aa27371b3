#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "capture/pcl_bridge.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {

namespace {
// Each point's mean distance to its k nearest neighbours, as PCL's StatisticalOutlierRemoval
// measures it (the same kd-tree, k + 1 neighbours with the point itself first, summed in that
// order in double, stored as float) — with the queries spread over the threads: PCL's filter
// queries on one thread, and the queries are nearly all of its time (bench speed: 60 of 112 ms of
// a view's preprocessing; the fused cloud of 24 views, ~0.9 s).
// A point whose search fails (none in a finite cloud) has no distance (-1).
std::vector<float> meanNeighbourDistances(const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, int k) {
  pcl::search::KdTree<pcl::PointXYZ> tree(false);  // unsorted, as PCL's filter asks (FLANN returns them sorted)
  tree.setInputCloud(cloud);
  std::vector<float> mean(cloud->size(), -1.f);
#pragma omp parallel
  {
    pcl::Indices nn;
    std::vector<float> d2;
#pragma omp for schedule(dynamic, 512)
    for (long i = 0; i < long(cloud->size()); ++i) {
      if (tree.nearestKSearch(int(i), k + 1, nn, d2) == 0) continue;
      double sum = 0;
      for (size_t j = 1; j < d2.size(); ++j) sum += std::sqrt(d2[j]);
      mean[size_t(i)] = float(sum / k);
    }
  }
  return mean;
}
}  // namespace

// Rusu et al. 2008 as PCL (1.13) computes it: a point goes when its mean distance exceeds the
// mean of all points' plus alpha standard deviations (the sample's, n − 1).
PointCloud removeStatisticalOutliers(const PointCloud& cloud, int k, double alpha) {
  if (k < 1) throw std::invalid_argument("removeStatisticalOutliers: k must be at least 1");
  const PointCloud finite = cloud.finitePoints();
  if (finite.size() <= size_t(k)) return finite;
  const std::vector<float> mean = meanNeighbourDistances(detail::toPclXYZ(finite), k);
  double sum = 0, sq_sum = 0, n = 0;
  for (float d : mean)
    if (d >= 0) sum += d, sq_sum += d * d, ++n;  // d * d in float, as PCL sums it
  const double threshold = sum / n + alpha * std::sqrt((sq_sum - sum * sum / n) / (n - 1));
  std::vector<size_t> kept;
  for (size_t i = 0; i < mean.size(); ++i)
    if (!(std::max(mean[i], 0.f) > threshold)) kept.push_back(i);
  return finite.select(kept);
}

}  // namespace plantrec
