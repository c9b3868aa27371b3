// The sugarcane paper's pipeline (Wang, Li, Zhou, AICT 2020), kept faithfully with PCL:
// NARF keypoints on each view's range image, FPFH at the keypoints with the whole cloud as the
// search surface, SAC-IA, then ICP. Where the paper gives no value, PCL's tutorials' defaults:
//   range image: 0.5° angular resolution, camera frame, sensor at the origin (NARF tutorial);
//   NARF support size 0.2 m (NARF tutorial);
//   normals radius 0.02 m, FPFH radius 0.05 m (FPFH tutorial's scale for Kinect-like data);
//   SAC-IA: min sample distance 0.05 m, max correspondence distance 0.01² (as the template
//   alignment tutorial passes it), 500 iterations;
//   ICP: 50 iterations, 5 cm correspondence distance (as the icp baseline).
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/range_image_border_extractor.h>
#include <pcl/keypoints/narf_keypoint.h>
#include <pcl/range_image/range_image.h>
#include <pcl/registration/ia_ransac.h>
#include <pcl/search/kdtree.h>

#include <cstdlib>

#include <pcl/console/print.h>

#include "capture/pcl_bridge.hpp"
#include "register/registration.hpp"
#include "register/stage_clock.hpp"

namespace plantrec {
namespace detail {

namespace {

constexpr float kAngularResolution = 0.5f * float(M_PI) / 180.f;
constexpr float kSupportSize = 0.2f;
constexpr double kNormalRadius = 0.02, kFpfhRadius = 0.05;

pcl::PointCloud<pcl::PointXYZ>::Ptr narfKeypoints(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  pcl::RangeImage range;
  range.createFromPointCloud(cloud, kAngularResolution, pcl::deg2rad(360.f), pcl::deg2rad(180.f),
                             Eigen::Affine3f::Identity(), pcl::RangeImage::CAMERA_FRAME, 0.f, 0.f, 1);
  range.setUnseenToMaxRange();
  pcl::RangeImageBorderExtractor borders;
  pcl::NarfKeypoint detector(&borders);
  detector.setRangeImage(&range);
  detector.getParameters().support_size = kSupportSize;
  pcl::PointCloud<int> indices;
  detector.compute(indices);
  pcl::PointCloud<pcl::PointXYZ>::Ptr keypoints(new pcl::PointCloud<pcl::PointXYZ>);
  for (const int i : indices.points) keypoints->push_back(pcl::PointXYZ(range[size_t(i)].x, range[size_t(i)].y, range[size_t(i)].z));
  return keypoints;
}

pcl::PointCloud<pcl::FPFHSignature33>::Ptr fpfhAtKeypoints(const pcl::PointCloud<pcl::PointXYZ>::Ptr& keypoints,
                                                           const pcl::PointCloud<pcl::PointXYZ>::Ptr& surface) {
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(surface);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(kNormalRadius);
  ne.setViewPoint(0, 0, 0);
  ne.compute(*normals);
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(keypoints);
  fpfh.setSearchSurface(surface);  // the whole cloud, as the paper says
  fpfh.setInputNormals(normals);
  fpfh.setSearchMethod(tree);
  fpfh.setRadiusSearch(kFpfhRadius);
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr features(new pcl::PointCloud<pcl::FPFHSignature33>);
  fpfh.compute(*features);
  return features;
}

}  // namespace

RegistrationResult registerPaper(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o) {
  RegistrationResult r;
  StageClock clock(r.times);
  const auto src = toPclXYZ(source), tgt = toPclXYZ(target);
  const auto ks = narfKeypoints(*src), kt = narfKeypoints(*tgt);
  clock.lap("narf keypoints");
  if (ks->size() < 3 || kt->size() < 3) {
    r.cause = VerdictReason::TooFewKeypoints;
    r.reason = "too few NARF keypoints (" + std::to_string(ks->size()) + ", " + std::to_string(kt->size()) + ")";
    return r;
  }
  const auto fs = fpfhAtKeypoints(ks, src), ft = fpfhAtKeypoints(kt, tgt);
  clock.lap("fpfh at keypoints");
  pcl::SampleConsensusInitialAlignment<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> sac;
  sac.setMinSampleDistance(0.05f);
  sac.setMaxCorrespondenceDistance(0.01f * 0.01f);
  sac.setMaximumIterations(500);
  sac.setInputSource(ks);
  sac.setSourceFeatures(fs);
  sac.setInputTarget(kt);
  sac.setTargetFeatures(ft);
  std::srand(unsigned(o.seed));  // SAC-IA draws its samples with std::rand
  pcl::PointCloud<pcl::PointXYZ> aligned;
  sac.align(aligned);
  const Eigen::Isometry3d coarse = isometryFromPcl(sac.getFinalTransformation());
  clock.lap("sac-ia");
  r.T_target_source = pclIcp(source, target, coarse, r.iterations);
  clock.lap("icp");
  assessOnGrid(source, target, o.fine_voxel, o, r);
  clock.lap("assessment");
  return r;
}

}  // namespace detail
}  // namespace plantrec
