#include "capture/view_preprocessing.hpp"

namespace plantrec {

PointCloud preprocessView(const Frame& frame, const Scan& scan, const ViewPreprocessingOptions& o,
                          ViewPreprocessingReport* report) {
  auto note = [&](const char* stage, const PointCloud& c) {
    if (report) report->stages.push_back({stage, c.size()});
  };
  Frame f = frame;
  if (o.remove_flying_pixels) f.depth = removeFlyingPixels(frame.depth, frame.depth_scale, o.flying);
  DepthToCloudOptions d;
  d.min_depth = o.min_depth.value_or(scan.min_depth);
  d.max_depth = o.max_depth.value_or(scan.max_depth);
  PointCloud cloud = depthToCloud(f, scan, d);
  note("depth to cloud", cloud);
  if (o.crop) cloud = cropBox(cloud, *o.crop), note("crop box", cloud);
  if (o.remove_plane) {
    PlaneRemovalResult plane = removeDominantPlane(cloud, o.plane_distance);
    cloud = std::move(plane.remaining);
    note("plane removal", cloud);
    if (plane.plane && report) {
      // The camera (the origin) is above the floor: orient the normal so that n·0 + d > 0.
      const Eigen::Vector4f pl = (*plane.plane)[3] < 0 ? Eigen::Vector4f(-*plane.plane) : *plane.plane;
      report->up = pl.head<3>().normalized();
    }
  }
  if (o.keep_central_cluster) cloud = keepCentralCluster(cloud, o.cluster_tolerance), note("central cluster", cloud);
  if (o.voxel_size > 0) cloud = voxelDownsample(cloud, o.voxel_size), note("voxel grid", cloud);
  if (o.remove_outliers) cloud = removeStatisticalOutliers(cloud, o.outlier_k, o.outlier_alpha), note("outlier removal", cloud);
  if (o.normal_radius > 0) estimateNormals(cloud, o.normal_radius, Eigen::Vector3f::Zero());
  return cloud;
}

}  // namespace plantrec
