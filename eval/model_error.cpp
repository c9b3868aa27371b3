#include "eval/model_error.hpp"

#include <cmath>

#include "capture/kd_tree_search.hpp"

namespace plantrec {
namespace {

// Each point's distance to the nearest of `to` (FLANN's exact kd-tree, as PCL's KdTreeFLANN).
std::vector<float> nearestDistances(const PointCloud& from, const PointCloud& to) {
  std::vector<float> d(from.size(), INFINITY);
  if (to.empty()) return d;
  const KdTreeSearch tree(to.points);
#pragma omp parallel
  {
    std::vector<int> idx;
    std::vector<float> d2;
#pragma omp for schedule(static)
    for (long i = 0; i < long(from.size()); ++i) {
      tree.nearestK(from.points[size_t(i)].data(), 1, idx, d2);
      if (!idx.empty()) d[size_t(i)] = std::sqrt(d2[0]);
    }
  }
  return d;
}

}  // namespace

ModelError modelError(const PointCloud& model_in, const TriangleMesh& truth, const std::vector<double>& taus,
                      double spacing, uint64_t seed) {
  ModelError out;
  const PointCloud model = model_in.finitePoints();
  const size_t n = size_t(std::ceil(truth.area() / (spacing * spacing)));
  const PointCloud samples = truth.samplePoints(std::max<size_t>(n, 1000), seed);
  out.model_points = model.size();
  out.truth_samples = samples.size();
  if (model.empty()) {
    for (double t : taus) out.scores.push_back({t, 0, 0, 0});
    out.chamfer_mm = INFINITY;
    return out;
  }
  const auto dp = nearestDistances(model, samples), dr = nearestDistances(samples, model);
  double mp = 0, mr = 0;
  for (float x : dp) mp += x;
  for (float x : dr) mr += x;
  out.chamfer_mm = 1000.0 * 0.5 * (mp / double(dp.size()) + mr / double(dr.size()));
  for (double t : taus) {
    const float tau = float(t / 1000.0);
    size_t p = 0, r = 0;
    for (float x : dp) p += x < tau;
    for (float x : dr) r += x < tau;
    FScore s{t, double(p) / double(dp.size()), double(r) / double(dr.size()), 0};
    s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
    out.scores.push_back(s);
  }
  return out;
}

}  // namespace plantrec
