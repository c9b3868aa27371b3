// The sugarcane paper's pipeline (Wang, Li, Zhou, AICT 2020), kept faithfully with PCL:
// NARF keypoints on each view's range image, FPFH at the keypoints with the whole cloud as the
// search surface, SAC-IA, then ICP. The paper gives none of the stages' parameters, and PCL's
// tutorials' (NARF support 0.2 m, SAC-IA 500 iterations, minimum sample distance 5 cm, maximum
// correspondence distance 0.01²) fail on a plant 1 m away (10.6° off on a simulated pair 30° apart, when
// this was set; 151° on the bench's Table 2 pair).
// Here each follows the clouds (paperParameters): what was measured to work on a ~1 m plant
// (NARF support 5 cm, normals 2 cm, FPFH 5 cm, minimum sample distance 2 cm, correspondences
// 5 cm, 5,000 iterations) scaled with the source's extent, no finer than its point spacing allows.
// ICP: 50 iterations, 5 cm correspondence distance (as the icp baseline).
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/range_image_border_extractor.h>
#include <pcl/keypoints/narf_keypoint.h>
#include <pcl/range_image/range_image.h>
#include <pcl/registration/ia_ransac.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <pcl/console/print.h>

#include "capture/median.hpp"
#include "capture/pcl_bridge.hpp"
#include "register/registration_methods.hpp"
#include "capture/stage_clock.hpp"

namespace plantrec {

using detail::isometryFromPcl;
using detail::toPclXYZ;

namespace {

// Fractions of the plant's extent (the robust diagonal of the source) that give, on a 1 m
// plant, the values measured to work (above), and the least multiple of the point spacing
// each must span to see structure rather than noise.
constexpr double kSupportPerExtent = 0.05, kMinSupportSpacings = 10;  // NARF support: 5 cm
constexpr double kNormalPerExtent = 0.02, kMinNormalSpacings = 4;     // normals: 2 cm
constexpr double kFpfhPerNormal = 2.5;                                // FPFH: 5 cm (Rusu: wider than the normals')
constexpr double kSamplePerExtent = 0.02;                             // SAC-IA sample spread: 2 cm
constexpr double kCorrespondencePerExtent = 0.05;                     // SAC-IA inlier distance: 5 cm
// SAC-IA draws 3 correspondences per iteration; to find an all-inlier draw with probability p at
// an inlier share w of the feature matches it needs N = log(1 − p) / log(1 − w³) iterations —
// p = 0.99, w = 0.1 (a plant's repeated leaves): 4,603.
constexpr double kSacConfidence = 0.99, kSacInlierShare = 0.1;
constexpr size_t kSpacingSample = 1000;  // points whose nearest-neighbour distance gives the spacing
constexpr double kExtentPercentile = 0.02;

struct PaperParameters {
  float angular_resolution = 0;  // rad: the range image at the cloud's own spacing (spacing / median range)
  float support_size = 0;        // NARF
  double normal_radius = 0, fpfh_radius = 0;
  float min_sample_distance = 0, max_correspondence = 0;  // SAC-IA
  int iterations = 0;
};

// The median nearest-neighbour distance of (a sample of) the cloud.
double pointSpacing(const pcl::PointCloud<pcl::PointXYZ>::Ptr& c) {
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(c);
  std::vector<double> d;
  std::vector<int> idx(2);
  std::vector<float> d2(2);
  const size_t step = std::max<size_t>(1, c->size() / kSpacingSample);
  for (size_t i = 0; i < c->size(); i += step)
    if (tree.nearestKSearch((*c)[i], 2, idx, d2) == 2) d.push_back(std::sqrt(double(d2[1])));
  return d.empty() ? 0.0 : median(d);
}

// The diagonal of the box of the 2nd to 98th percentiles of each coordinate, and the median range.
std::pair<double, double> extentAndRange(const PointCloud& c) {
  std::vector<double> axis[3], range;
  for (const auto& p : c.points) {
    for (int k = 0; k < 3; ++k) axis[k].push_back(p[k]);
    range.push_back(p.norm());
  }
  Eigen::Vector3d lo, hi;
  for (int k = 0; k < 3; ++k) {
    std::sort(axis[k].begin(), axis[k].end());
    lo[k] = axis[k][size_t(kExtentPercentile * double(axis[k].size()))];
    hi[k] = axis[k][size_t((1 - kExtentPercentile) * double(axis[k].size() - 1))];
  }
  return {(hi - lo).norm(), median(range)};
}

PaperParameters paperParameters(const PointCloud& source, const pcl::PointCloud<pcl::PointXYZ>::Ptr& src) {
  const auto [extent, range] = extentAndRange(source);
  const double spacing = pointSpacing(src);
  PaperParameters p;
  p.angular_resolution = float(std::max(spacing, 1e-4) / std::max(range, 1e-3));
  p.support_size = float(std::max(kSupportPerExtent * extent, kMinSupportSpacings * spacing));
  p.normal_radius = std::max(kNormalPerExtent * extent, kMinNormalSpacings * spacing);
  p.fpfh_radius = kFpfhPerNormal * p.normal_radius;
  p.min_sample_distance = float(kSamplePerExtent * extent);
  p.max_correspondence = float(kCorrespondencePerExtent * extent);
  p.iterations = int(std::ceil(std::log(1 - kSacConfidence) / std::log(1 - std::pow(kSacInlierShare, 3))));
  return p;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr narfKeypoints(const pcl::PointCloud<pcl::PointXYZ>& cloud, const PaperParameters& p) {
  pcl::RangeImage range;
  range.createFromPointCloud(cloud, p.angular_resolution, pcl::deg2rad(360.f), pcl::deg2rad(180.f),
                             Eigen::Affine3f::Identity(), pcl::RangeImage::CAMERA_FRAME, 0.f, 0.f, 1);
  range.setUnseenToMaxRange();
  pcl::RangeImageBorderExtractor borders;
  pcl::NarfKeypoint detector(&borders);
  detector.setRangeImage(&range);
  detector.getParameters().support_size = p.support_size;
  pcl::PointCloud<int> indices;
  detector.compute(indices);
  pcl::PointCloud<pcl::PointXYZ>::Ptr keypoints(new pcl::PointCloud<pcl::PointXYZ>);
  for (const int i : indices.points) keypoints->push_back(pcl::PointXYZ(range[size_t(i)].x, range[size_t(i)].y, range[size_t(i)].z));
  return keypoints;
}

pcl::PointCloud<pcl::FPFHSignature33>::Ptr fpfhAtKeypoints(const pcl::PointCloud<pcl::PointXYZ>::Ptr& keypoints,
                                                           const pcl::PointCloud<pcl::PointXYZ>::Ptr& surface,
                                                           const PaperParameters& p) {
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  pcl::PointCloud<pcl::Normal>::Ptr normals(new pcl::PointCloud<pcl::Normal>);
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(surface);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(p.normal_radius);
  ne.setViewPoint(0, 0, 0);
  ne.compute(*normals);
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud(keypoints);
  fpfh.setSearchSurface(surface);  // the whole cloud, as the paper says
  fpfh.setInputNormals(normals);
  fpfh.setSearchMethod(tree);
  fpfh.setRadiusSearch(p.fpfh_radius);
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr features(new pcl::PointCloud<pcl::FPFHSignature33>);
  fpfh.compute(*features);
  return features;
}

}  // namespace

RegistrationResult registerPaper(const PointCloud& source, const PointCloud& target, const RegistrationOptions& o,
                                 const RegistrationInputs& in) {
  RegistrationResult r;
  StageClock clock(r.times);
  const auto src = toPclXYZ(source), tgt = toPclXYZ(target);
  const PaperParameters p = paperParameters(source, src);
  const auto ks = narfKeypoints(*src, p), kt = narfKeypoints(*tgt, p);
  clock.lap("narf keypoints");
  if (ks->size() < 3 || kt->size() < 3) {
    r.cause = VerdictReason::TooFewKeypoints;
    r.reason = "too few NARF keypoints (" + std::to_string(ks->size()) + ", " + std::to_string(kt->size()) + ")";
    return r;
  }
  const auto fs = fpfhAtKeypoints(ks, src, p), ft = fpfhAtKeypoints(kt, tgt, p);
  clock.lap("fpfh at keypoints");
  pcl::SampleConsensusInitialAlignment<pcl::PointXYZ, pcl::PointXYZ, pcl::FPFHSignature33> sac;
  sac.setMinSampleDistance(p.min_sample_distance);
  sac.setMaxCorrespondenceDistance(p.max_correspondence * p.max_correspondence);  // PCL's SAC-IA takes it squared
  sac.setMaximumIterations(p.iterations);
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
  r.hypothesis = HypothesisSource::FeatureMatches;
  clock.lap("icp");
  assessOnFineGrid(source, target, o, in, r);
  clock.lap("assessment");
  return r;
}

}  // namespace plantrec
