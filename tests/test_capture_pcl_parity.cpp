// Where plantrec replaces a PCL filter for speed, it keeps PCL's answer: the same points, on any
// number of threads.
#include <gtest/gtest.h>
#include <omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/search/kdtree.h>

#include <random>

#include "capture/kd_tree_search.hpp"
#include "capture/pcl_bridge.hpp"
#include "capture/ply_io.hpp"
#include "capture/preprocess.hpp"
#include "test_support.hpp"

namespace plantrec {
namespace {

// A curved, noisy sheet (a leaf) with a sparse spray of points off it, and duplicates.
PointCloud sprayedSheet(unsigned seed) {
  PointCloud c;
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, 0.002f);
  for (int i = 0; i < 120; ++i)
    for (int j = 0; j < 90; ++j) {
      const float x = -0.3f + float(i) * 0.005f, y = -0.2f + float(j) * 0.005f;
      c.points.emplace_back(x, y, 1.0f + 0.4f * x * x + noise(rng));
    }
  std::uniform_real_distribution<float> u(-0.3f, 0.3f), off(0.01f, 0.3f);
  for (int k = 0; k < 600; ++k) c.points.emplace_back(u(rng), u(rng), 1.0f - off(rng));
  for (int k = 0; k < 50; ++k) c.points.push_back(c.points[size_t(k) * 97]);
  return c;
}

std::vector<Eigen::Vector3f> pclStatisticalOutlierRemoval(const PointCloud& c, int k, double alpha) {
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(detail::toPclXYZ(c));
  sor.setMeanK(k);
  sor.setStddevMulThresh(alpha);
  pcl::Indices kept;
  sor.filter(kept);
  std::vector<Eigen::Vector3f> out;
  for (int i : kept) out.push_back(c.points[size_t(i)]);
  return out;
}

TEST(StatisticalOutliers, KeepsWhatPclKeepsOnAnyNumberOfThreads) {
  for (unsigned seed : {1u, 2u}) {
    const PointCloud c = sprayedSheet(seed);
    for (const auto& [k, alpha] : {std::pair{50, 1.0}, std::pair{20, 2.0}}) {
      const std::vector<Eigen::Vector3f> expected = pclStatisticalOutlierRemoval(c, k, alpha);
      ASSERT_LT(expected.size(), c.size() - 300) << "the spray is partly removed";
      for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        EXPECT_EQ(removeStatisticalOutliers(c, k, alpha).points, expected) << "seed " << seed << ", k " << k << ", " << threads << " threads";
      }
    }
  }
  omp_set_num_threads(omp_get_num_procs());
}

// A room's view kept whole (--keep-plane): a dense plant-sized sheet on a floor of a few metres
// whose points lie centimetres apart, so that most of the floor's queries find their k nearest
// many grid cells away (the grid is sized for the sheet's density).
TEST(StatisticalOutliers, KeepsWhatPclKeepsWhereMostPointsAreSparse) {
  PointCloud c = sprayedSheet(3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> jitter(-0.004f, 0.004f);
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j < 60; ++j) c.points.emplace_back(-1.5f + 0.04f * float(i) + jitter(rng), 0.5f + jitter(rng), 0.2f + 0.05f * float(j) + jitter(rng));
  for (const auto& [k, alpha] : {std::pair{50, 1.0}, std::pair{20, 2.0}}) {
    const std::vector<Eigen::Vector3f> expected = pclStatisticalOutlierRemoval(c, k, alpha);
    ASSERT_LT(expected.size(), c.size()) << "some points are outliers";
    EXPECT_EQ(removeStatisticalOutliers(c, k, alpha).points, expected) << "k " << k;
  }
}

// A real range scan (the Stanford bunny: 40k points, half-millimetre spacing, real scanner
// noise), not a cloud built for the test.
TEST(StatisticalOutliers, KeepsWhatPclKeepsOnARealRangeScan) {
  const std::filesystem::path ply = test::sharedData() / "bunny" / "bun000.ply";
  if (!std::filesystem::exists(ply)) GTEST_SKIP() << ply << " is absent (../shared/data)";
  const PointCloud c = readPlyCloud(ply);
  ASSERT_GT(c.size(), 40000u);
  for (const auto& [k, alpha] : {std::pair{50, 1.0}, std::pair{20, 2.0}}) {
    const std::vector<Eigen::Vector3f> expected = pclStatisticalOutlierRemoval(c, k, alpha);
    ASSERT_LT(expected.size(), c.size()) << "some points are outliers";
    EXPECT_EQ(removeStatisticalOutliers(c, k, alpha).points, expected) << "k " << k;
  }
}

// What estimateNormals did with PCL's NormalEstimationOMP: the reference it must match.
std::vector<Eigen::Vector3f> pclNormals(const PointCloud& c, double radius, const Eigen::Vector3f& viewpoint) {
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(detail::toPclXYZ(c));
  ne.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  ne.setRadiusSearch(radius);
  ne.setKSearch(0);
  ne.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  std::vector<Eigen::Vector3f> out;
  for (size_t i = 0; i < c.size(); ++i) {
    Eigen::Vector3f n = normals.points[i].getNormalVector3fMap();
    if (!n.allFinite() || n.squaredNorm() < 0.5f) n = (viewpoint - c.points[i]).normalized();
    out.push_back(n);
  }
  return out;
}

// The sheet with its spray (isolated points get the fallback towards the viewpoint) and the real
// bunny scan, at radii holding a few and some hundred neighbours, on one and two threads.
TEST(Normals, AreNormalEstimationOmpsOnASprayedSheetAndARealRangeScan) {
  std::vector<std::pair<PointCloud, double>> cases{{sprayedSheet(1), 0.012}, {sprayedSheet(2), 0.006}};
  const std::filesystem::path ply = test::sharedData() / "bunny" / "bun000.ply";
  if (std::filesystem::exists(ply)) cases.emplace_back(readPlyCloud(ply), 0.004);
  for (const auto& [cloud, radius] : cases) {
    const Eigen::Vector3f viewpoint(0.05f, -0.1f, -0.4f);
    const std::vector<Eigen::Vector3f> expected = pclNormals(cloud, radius, viewpoint);
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      PointCloud c = cloud;
      estimateNormals(c, radius, viewpoint);
      EXPECT_EQ(c.normals, expected) << cloud.size() << " points, radius " << radius << ", " << threads << " threads";
    }
  }
  omp_set_num_threads(omp_get_num_procs());
  if (!std::filesystem::exists(ply)) GTEST_SKIP() << ply << " is absent (../shared/data): the sheets alone were compared";
}

// Nearest neighbours (k = 1, 7, and past FLANN's heap threshold of 250) and radius searches
// against PCL's KdTreeFLANN: the same indices in the same order, the same squared distances.
TEST(KdTreeSearch, FindsWhatPclsKdTreeFlannFinds) {
  const PointCloud c = sprayedSheet(3);
  std::vector<float> xyz;
  for (const auto& p : c.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  const KdTreeSearch tree(xyz.data(), c.size(), 3);
  pcl::KdTreeFLANN<pcl::PointXYZ> pcl_tree;
  pcl_tree.setInputCloud(detail::toPclXYZ(c));
  std::vector<int> idx, pcl_idx;
  std::vector<float> d2, pcl_d2;
  for (size_t i = 0; i < c.size(); i += 37) {
    const Eigen::Vector3f q = c.points[i] + Eigen::Vector3f(0.001f, -0.002f, 0.0005f);
    const pcl::PointXYZ pq(q.x(), q.y(), q.z());
    for (int k : {1, 7, 300}) {
      tree.nearestK(q.data(), k, idx, d2);
      pcl_tree.nearestKSearch(pq, k, pcl_idx, pcl_d2);
      ASSERT_EQ(idx, pcl_idx) << "k " << k << " at point " << i;
      ASSERT_EQ(d2, pcl_d2) << "k " << k << " at point " << i;
    }
    tree.withinRadius(q.data(), 0.01, idx, d2);
    pcl_tree.radiusSearch(pq, 0.01, pcl_idx, pcl_d2);
    ASSERT_EQ(idx, pcl_idx) << "radius at point " << i;
    ASSERT_EQ(d2, pcl_d2) << "radius at point " << i;
  }
}

}  // namespace
}  // namespace plantrec
