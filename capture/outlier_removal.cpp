#include <pcl/filters/statistical_outlier_removal.h>

#include <stdexcept>

#include "capture/pcl_bridge.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {

PointCloud removeStatisticalOutliers(const PointCloud& cloud, int k, double alpha) {
  if (k < 1) throw std::invalid_argument("removeStatisticalOutliers: k must be at least 1");
  const PointCloud finite = cloud.finitePoints();
  if (finite.size() <= size_t(k)) return finite;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(detail::toPclXYZ(finite));
  sor.setMeanK(k);
  sor.setStddevMulThresh(alpha);
  pcl::Indices kept;
  sor.filter(kept);
  return finite.select(std::vector<size_t>(kept.begin(), kept.end()));
}

}  // namespace plantrec
