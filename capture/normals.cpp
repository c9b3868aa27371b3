#include <pcl/features/normal_3d_omp.h>
#include <pcl/search/kdtree.h>

#include <stdexcept>

#include "capture/pcl_bridge.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {

void estimateNormals(PointCloud& cloud, double radius, const Eigen::Vector3f& viewpoint) {
  if (!(radius > 0)) throw std::invalid_argument("estimateNormals: radius must be positive");
  cloud.normals.assign(cloud.size(), Eigen::Vector3f::Zero());
  if (cloud.empty()) return;
  auto pcl_cloud = detail::toPclXYZ(cloud);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(pcl_cloud);
  ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch(radius);
  ne.setKSearch(0);
  ne.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  for (size_t i = 0; i < cloud.size(); ++i) {
    Eigen::Vector3f nrm = normals.points[i].getNormalVector3fMap();
    if (!nrm.allFinite() || nrm.squaredNorm() < 0.5f) nrm = (viewpoint - cloud.points[i]).normalized();
    cloud.normals[i] = nrm;
  }
}

}  // namespace plantrec
