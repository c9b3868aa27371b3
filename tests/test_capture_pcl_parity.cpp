// Where plantrec replaces a PCL filter for speed, it keeps PCL's answer: the same points, on any
// number of threads.
#include <gtest/gtest.h>
#include <omp.h>
#include <pcl/filters/statistical_outlier_removal.h>

#include <random>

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

}  // namespace
}  // namespace plantrec
