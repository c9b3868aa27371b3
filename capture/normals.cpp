#include <pcl/common/centroid.h>
#include <pcl/features/normal_3d.h>

#include <stdexcept>

#include "capture/kd_tree_search.hpp"
#include "capture/pcl_bridge.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {
namespace {

// Points per block of the parallel loop (each point writes only its own normal).
constexpr long kPointsPerChunk = 256;

// PCL's NormalEstimation for one point: the plane of its neighbours within the radius (PCA,
// pcl::computePointNormal) turned towards the viewpoint; false with fewer than 3 neighbours.
bool pointNormal(const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& neighbours, const Eigen::Vector3f& viewpoint,
                 size_t i, Eigen::Vector3f& out) {
  Eigen::Vector4f plane;
  float curvature = 0;
  if (!pcl::computePointNormal(cloud, neighbours, plane, curvature)) return false;
  float nx = plane[0], ny = plane[1], nz = plane[2];
  pcl::flipNormalTowardsViewpoint(cloud.points[i], viewpoint.x(), viewpoint.y(), viewpoint.z(), nx, ny, nz);
  out = Eigen::Vector3f(nx, ny, nz);
  return true;
}

}  // namespace

// The neighbours come from FLANN's kd-tree as PCL's search::KdTree finds them (KdTreeSearch: the
// same tree and order, without FLANN's per-query thread team), so the normals are PCL's
// NormalEstimationOMP's bit for bit (test: Normals.AreNormalEstimationOmpsOnARealRangeScan).
void estimateNormals(PointCloud& cloud, double radius, const Eigen::Vector3f& viewpoint) {
  if (!(radius > 0)) throw std::invalid_argument("estimateNormals: radius must be positive");
  cloud.normals.assign(cloud.size(), Eigen::Vector3f::Zero());
  if (cloud.empty()) return;
  const auto pcl_cloud = detail::toPclXYZ(cloud);  // pcl::computePointNormal reads a PCL cloud
  const KdTreeSearch tree(cloud.points);
#pragma omp parallel
  {
    pcl::Indices neighbours;
    std::vector<float> d2;
#pragma omp for schedule(dynamic, kPointsPerChunk)
    for (long k = 0; k < long(cloud.size()); ++k) {
      const size_t i = size_t(k);
      tree.withinRadius(cloud.points[i].data(), radius, neighbours, d2);
      Eigen::Vector3f n;
      if (!pointNormal(*pcl_cloud, neighbours, viewpoint, i, n) || !n.allFinite() || n.squaredNorm() < 0.5f)
        n = (viewpoint - cloud.points[i]).normalized();
      cloud.normals[i] = n;
    }
  }
}

}  // namespace plantrec
