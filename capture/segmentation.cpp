// Plant segmentation in cluttered recordings: dominant plane removal and the central cluster.
#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "capture/flat_hash_index.hpp"
#include "capture/pcl_bridge.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {
namespace {
constexpr double kMadToSigma = 1.4826;   // σ of a normal distribution from its median |deviation|
constexpr double kPlaneBandSigmas = 3;   // the removed band in front of the plane, in σ
// The plane's noise is measured per range bin (ToF noise grows with distance and grazing
// incidence: a daylight floor is 5 mm noisy at 1.5 m, 10–15 mm at 2.5 m) from the points within
// kSigmaWindow of it — wider than the RANSAC threshold, whose inliers would truncate the spread.
constexpr double kSigmaWindow = 0.05;    // m
constexpr double kRangeBin = 0.25;       // m
constexpr size_t kMinBinPoints = 50;     // fewer: the bin takes the σ of all of them
// The RANSAC plane is refitted this many times to the points within kPlaneBandSigmas σ of it,
// each weighted by 1/σ² of its range: a least-squares fit to the RANSAC inliers alone (a 1 cm
// band in 10 mm noise) keeps whatever tilt the sample had — measured on daylight floors, 0.1–0.65°
// per view, where the refitted planes are within a few hundredths of a degree.
constexpr int kPlaneRefits = 3;
// A floor or table hides what lies behind it: a plane that points are seen through — behind its
// band, in the directions its own points fill — is not a support but a cut through the plant
// (no floor in view: RANSAC finds a leaf, the soil or the pot's front, and everything behind it
// went). Directions on a grid of kSeenThroughCell (x/z, y/z; ~3.7 Kinect pixels, ~13 to a cell).
// What is seen through is a surface: a cell counts only with kMinThroughPerCell points behind the
// band. A floor's own noise tail and speckle lie behind it one point to a cell — and smoothing a
// daylight frame (depth_smoothing) pulls more of it behind: counted point by point, smoothed
// daylight floors measured 0.14-0.54 % of the band, and three of the 24 floors of the bench's
// daylight greenhouse scan were refused at the 0.5 % line: those views kept their floor, in the
// plant's cloud and in what they were registered on (4.3 s of the scan's 10.3 s).
// Measured, share of the band's points in such cells (simulated, `plantrec cloud --remove-plane`
// and reconstruct's smoothed frames): floors in the floor, room, clutter and greenhouse scenes,
// indoor, daylight and daylight at 3x noise, 0-0.043 %; planes RANSAC found with no floor in view
// (sugarcane, maize and a potted pepper, indoor and daylight, 68 frames, smoothed where
// reconstruct smooths): 0.49-12 %.
constexpr double kSeenThroughCell = 0.01;
constexpr int kMinThroughPerCell = 3;
constexpr double kMaxSeenThroughShare = 0.0015;
constexpr int kMinClusterPoints = 50;
constexpr double kAimConeDeg = 10;       // a cluster the optical axis passes this near is aimed at
constexpr double kFragmentShare = 0.1;   // aimed-at clusters under this share of the largest are fragments
// How far a plant's pieces reach from the aimed-at one (m, box to box): a metre-tall sugarcane
// aimed at mid-height, its leaves 0.6 m out; a person 2 m away stays out.
constexpr double kPlantReach = 0.8;
}  // namespace

namespace {
// Robust σ (1.4826 × median |r|, the MAD of a normal distribution) of the residuals near the
// plane, overall and per range bin.
struct PlaneNoise {
  double overall = 0;
  std::vector<double> per_bin;
  double at(float range) const {
    const size_t b = size_t(std::max(0.0, double(range) / kRangeBin));
    return b < per_bin.size() && per_bin[b] > 0 ? per_bin[b] : overall;
  }
};

double madSigma(std::vector<float>& r) {
  std::nth_element(r.begin(), r.begin() + long(r.size() / 2), r.end());
  return kMadToSigma * r[r.size() / 2];
}

PlaneNoise planeNoiseByRange(const PointCloud& cloud, const Eigen::Vector4f& plane) {
  std::vector<float> all;
  std::vector<std::vector<float>> bins;
  for (const auto& p : cloud.points) {
    const float r = std::abs(plane.head<3>().dot(p) + plane[3]);
    if (r > kSigmaWindow) continue;
    all.push_back(r);
    const size_t b = size_t(double(p.norm()) / kRangeBin);
    if (b >= bins.size()) bins.resize(b + 1);
    bins[b].push_back(r);
  }
  PlaneNoise n;
  if (all.empty()) return n;
  n.overall = madSigma(all);
  n.per_bin.assign(bins.size(), 0.0);
  for (size_t b = 0; b < bins.size(); ++b)
    if (bins[b].size() >= kMinBinPoints) n.per_bin[b] = madSigma(bins[b]);
  return n;
}

// The share (of the band's points) of points behind the band whose direction from the camera is
// one the band's own points fill, in cells holding kMinThroughPerCell of them: a surface seen
// through the plane. Directions as cells of a bitmap over the band's extent.
double seenThroughShare(const PointCloud& cloud, const Eigen::Vector4f& plane, const std::vector<double>& band) {
  auto cell = [](const Eigen::Vector3f& p) {
    return Eigen::Vector2i(int(std::floor(p.x() / p.z() / kSeenThroughCell)), int(std::floor(p.y() / p.z() / kSeenThroughCell)));
  };
  auto side = [&](size_t i) { return plane.head<3>().dot(cloud.points[i]) + plane[3]; };  // > 0: the camera's side
  std::vector<size_t> in_band;
  Eigen::AlignedBox2i box;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points[i].z() > 0 && std::abs(side(i)) <= band[i]) in_band.push_back(i), box.extend(cell(cloud.points[i]));
  if (in_band.empty()) return 0.0;
  const Eigen::Vector2i size = box.sizes() + Eigen::Vector2i::Ones();
  std::vector<bool> covered(size_t(size.x()) * size_t(size.y()), false);
  auto at = [&](const Eigen::Vector2i& k) { return size_t(k.y() - box.min().y()) * size_t(size.x()) + size_t(k.x() - box.min().x()); };
  for (size_t i : in_band) covered[at(cell(cloud.points[i]))] = true;
  std::vector<int> behind(covered.size(), 0);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].z() <= 0 || side(i) >= -band[i]) continue;
    const Eigen::Vector2i k = cell(cloud.points[i]);
    if (box.contains(k) && covered[at(k)]) ++behind[at(k)];
  }
  size_t through = 0;
  for (int b : behind) through += b >= kMinThroughPerCell ? size_t(b) : 0;
  return double(through) / double(in_band.size());
}

// The weighted least-squares plane (centroid and smallest principal axis of the weighted
// scatter) of the points within kPlaneBandSigmas σ(range) of `plane`; `plane` when too few.
Eigen::Vector4f refitPlane(const PointCloud& cloud, const Eigen::Vector4f& plane, const PlaneNoise& noise) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  double wsum = 0;
  for (const auto& p : cloud.points) {
    const double sigma = std::max(1e-3, noise.at(p.norm()));
    if (std::abs(plane.head<3>().dot(p) + plane[3]) > kPlaneBandSigmas * sigma) continue;
    const double w = 1 / (sigma * sigma);
    const Eigen::Vector3d x = p.cast<double>();
    wsum += w, c += w * x, S += w * x * x.transpose();
  }
  if (!(wsum > 0)) return plane;
  c /= wsum;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S / wsum - c * c.transpose());
  Eigen::Vector3d n = eig.eigenvectors().col(0);
  if (n.dot(plane.head<3>().cast<double>()) < 0) n = -n;
  Eigen::Vector4f out;
  out << n.cast<float>(), float(-n.dot(c));
  return out;
}
}  // namespace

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
  if (double(inliers.indices.size()) < min_share * double(finite.size()) || coeffs.values.size() != 4) return result;
  Eigen::Vector4f plane(coeffs.values[0], coeffs.values[1], coeffs.values[2], coeffs.values[3]);
  plane /= plane.head<3>().norm();
  if (plane[3] < 0) plane = -plane;  // the camera (the origin) on the positive side
  const PlaneNoise sample_noise = planeNoiseByRange(finite, plane);  // the weights: barely move with the refits
  for (int k = 0; k < kPlaneRefits; ++k) plane = refitPlane(finite, plane, sample_noise);
  const PlaneNoise noise = planeNoiseByRange(finite, plane);
  result.residual_sigma = noise.overall;
  std::vector<double> band(finite.size());
  for (size_t i = 0; i < finite.size(); ++i) band[i] = std::max(distance, kPlaneBandSigmas * noise.at(finite.points[i].norm()));
  const double through = seenThroughShare(finite, plane, band);
  if (through > kMaxSeenThroughShare) return result;
  std::vector<size_t> keep;
  for (size_t i = 0; i < finite.size(); ++i)
    if (plane.head<3>().dot(finite.points[i]) + plane[3] > band[i]) keep.push_back(i);
  result.removed = finite.size() - keep.size();
  result.remaining = finite.select(keep);
  result.plane = plane;
  return result;
}

namespace {
// The clusters of `cloud` (Euclidean, PCL), each a sorted list of indices.
std::vector<std::vector<size_t>> euclideanClusters(const PointCloud& cloud, double tolerance, int min_points) {
  auto pcl_cloud = detail::toPclXYZ(cloud);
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
  std::vector<std::vector<size_t>> out;
  for (const auto& c : clusters) {
    out.emplace_back(c.indices.begin(), c.indices.end());
    std::sort(out.back().begin(), out.back().end());
  }
  return out;
}

// The gap between two boxes (0 where they overlap).
float boxGap(const Eigen::AlignedBox3f& a, const Eigen::AlignedBox3f& b) {
  const Eigen::Vector3f d = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0f);
  return d.norm();
}

float medianOf(std::vector<float> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

// (preprocess.hpp) Measured beside PCL's EuclideanClusterExtraction (kd-tree radius search) on
// 24 preprocessed sugarcane views: the reconstruction's preprocessing 4.2 s with PCL's, 1.x s with
// this (1.7 s without isolation) — PCL's radius queries over dense leaves were the cost.
std::vector<std::vector<size_t>> voxelClusters(const PointCloud& cloud, double tolerance, int min_points) {
  const float inv = float(2.0 / tolerance);
  FlatHashIndex index;
  std::vector<uint32_t> voxel_of(cloud.size()), parent;
  std::vector<Eigen::Vector3i> coords;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3i c = (cloud.points[i] * inv).array().floor().cast<int>();
    const uint32_t id = index.insert(packVoxelKey(c.x(), c.y(), c.z()), uint32_t(coords.size()));
    if (id == coords.size()) coords.push_back(c), parent.push_back(id);
    voxel_of[i] = id;
  }
  auto root = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];  // path halving
    return v;
  };
  for (uint32_t v = 0; v < coords.size(); ++v)
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = coords[v] + Eigen::Vector3i(dx, dy, dz);
          const uint32_t w = index.find(packVoxelKey(n.x(), n.y(), n.z()));
          if (w == FlatHashIndex::kNone) continue;
          const uint32_t a = root(v), b = root(w);
          if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the smaller root: deterministic
        }
  std::vector<int> cluster_of_root(coords.size(), -1);
  std::vector<std::vector<size_t>> clusters;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint32_t r = root(voxel_of[i]);
    if (cluster_of_root[r] < 0) cluster_of_root[r] = int(clusters.size()), clusters.emplace_back();
    clusters[size_t(cluster_of_root[r])].push_back(i);
  }
  std::vector<std::vector<size_t>> out;
  for (auto& c : clusters)
    if (int(c.size()) >= min_points) out.push_back(std::move(c));
  return out;
}

PointCloud keepAimedCluster(const PointCloud& cloud, double tolerance, double merge_gap) {
  const PointCloud finite = cloud.finitePoints();
  if (finite.empty()) return finite;
  const auto clusters = voxelClusters(finite, tolerance, kMinClusterPoints);
  if (clusters.empty()) return PointCloud{};
  struct Candidate {
    float min_angle = 0, median_depth = 0;
    Eigen::AlignedBox3f box;
  };
  std::vector<Candidate> cand(clusters.size());
  size_t largest_aimed = 0;
  float min_angle_any = std::numeric_limits<float>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    std::vector<float> depth;
    cand[c].min_angle = std::numeric_limits<float>::infinity();
    for (size_t i : clusters[c]) {
      const Eigen::Vector3f& p = finite.points[i];
      cand[c].min_angle = std::min(cand[c].min_angle, std::atan2(p.head<2>().norm(), p.z()));
      depth.push_back(p.z());
      cand[c].box.extend(p);
    }
    cand[c].median_depth = medianOf(depth);
    min_angle_any = std::min(min_angle_any, cand[c].min_angle);
  }
  // Aimed at: the clusters the optical axis passes near (or the nearest to it, when none does).
  const float cone = std::max(float(kAimConeDeg * M_PI / 180), min_angle_any);
  for (size_t c = 0; c < clusters.size(); ++c)
    if (cand[c].min_angle <= cone) largest_aimed = std::max(largest_aimed, clusters[c].size());
  // Of those, the nearest that is no fragment: the plant before a person or pole behind it.
  size_t best = clusters.size();
  for (size_t c = 0; c < clusters.size(); ++c) {
    if (cand[c].min_angle > cone || double(clusters[c].size()) < kFragmentShare * double(largest_aimed)) continue;
    if (best == clusters.size() || cand[c].median_depth < cand[best].median_depth) best = c;
  }
  // ...and the pieces of it that thin stalks, speckle or occlusion tore off: clusters within
  // merge_gap of what is kept (box to box), transitively — but no farther than a plant reaches
  // from the aimed-at cluster: in daylight, chains of speckle lead on to whatever stands behind.
  std::vector<char> kept(clusters.size(), 0);
  kept[best] = 1;
  for (bool grew = true; grew;) {
    grew = false;
    for (size_t c = 0; c < clusters.size(); ++c) {
      if (kept[c] || boxGap(cand[c].box, cand[best].box) > float(kPlantReach)) continue;
      for (size_t k = 0; k < clusters.size() && !kept[c]; ++k)
        if (kept[k] && boxGap(cand[c].box, cand[k].box) <= float(merge_gap)) kept[c] = 1, grew = true;
    }
  }
  std::vector<size_t> keep;
  for (size_t c = 0; c < clusters.size(); ++c)
    if (kept[c]) keep.insert(keep.end(), clusters[c].begin(), clusters[c].end());
  std::sort(keep.begin(), keep.end());
  return finite.select(keep);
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
  const auto clusters = euclideanClusters(finite, tolerance, min_points);
  if (clusters.empty()) return PointCloud{};
  size_t best = 0;
  float best_dist = std::numeric_limits<float>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    Eigen::Vector3f mean = Eigen::Vector3f::Zero();
    for (size_t i : clusters[c]) mean += finite.points[i];
    mean /= float(clusters[c].size());
    const float d = (mean - *centre).norm();
    if (d < best_dist) best_dist = d, best = c;
  }
  const std::vector<size_t>& keep = clusters[best];
  return finite.select(keep);
}

}  // namespace plantrec
