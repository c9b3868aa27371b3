#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "capture/neighbour_grid.hpp"
#include "capture/preprocess.hpp"

namespace plantrec {

namespace {
// Each point's mean distance to its k nearest neighbours, as PCL's StatisticalOutlierRemoval
// measures it (k + 1 neighbours with the point itself first, ascending, summed in that order in
// double, stored as float), the neighbours from a grid (capture/neighbour_grid.hpp) instead of
// PCL's kd-tree: the same values (tests/test_capture_pcl_parity.cpp), up to 1.8x as fast.
std::vector<float> meanNeighbourDistances(const std::vector<Eigen::Vector3f>& points, int k) {
  const NeighbourGrid grid(points, k + 1);
  std::vector<float> mean(points.size());
#pragma omp parallel
  {
    std::vector<float> d2;
#pragma omp for schedule(dynamic, 512)
    for (long i = 0; i < long(points.size()); ++i) {
      grid.kNearestSquaredDistances(size_t(i), k + 1, d2);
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
  const std::vector<float> mean = meanNeighbourDistances(finite.points, k);
  double sum = 0, sq_sum = 0;
  for (float d : mean) sum += d, sq_sum += d * d;  // d * d in float, as PCL sums it
  const double n = double(mean.size());
  const double threshold = sum / n + alpha * std::sqrt((sq_sum - sum * sum / n) / (n - 1));
  std::vector<size_t> kept;
  for (size_t i = 0; i < mean.size(); ++i)
    if (!(mean[i] > threshold)) kept.push_back(i);
  return finite.select(kept);
}

}  // namespace plantrec
