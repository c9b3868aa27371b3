#include "fuse/view_consistency.hpp"

#include <algorithm>
#include <memory>

#include "capture/median.hpp"
#include "fuse/multiview_refinement.hpp"

namespace plantrec {
namespace {

// Points (and normals, where the cloud has them) evenly spread over the cloud.
PointCloud evenSample(const PointCloud& c, size_t count) {
  std::vector<size_t> picked;
  const size_t step = std::max<size_t>(1, c.size() / std::max<size_t>(1, count));
  for (size_t k = 0; k < c.size(); k += step) picked.push_back(k);
  return c.select(picked);
}

// The share of view i's sample, moved into view j's camera, that j saw through (-1: no pixel of j
// says anything).
double seenThrough(const PointCloud& sample_i, const Eigen::Isometry3d& T_j_i, const FreeSpaceTest& test_j) {
  const Eigen::Isometry3f T = T_j_i.cast<float>();
  std::vector<Eigen::Vector3f> moved;
  moved.reserve(sample_i.size());
  for (const auto& p : sample_i.points) moved.push_back(T * p);
  return test_j.violation(moved, rotatedNormals(sample_i, T));
}

}  // namespace

std::vector<ViewDisagreement> disagreeingViews(const std::vector<const PointCloud*>& clouds, const std::vector<TargetView>& views,
                                               const std::vector<Eigen::Isometry3d>& T, const std::vector<bool>& registered,
                                               const ViewConsistencyOptions& o) {
  const size_t n = clouds.size();
  std::vector<PointCloud> sample(n);
  std::vector<std::unique_ptr<FreeSpaceTest>> test(n);
  for (size_t i = 0; i < n; ++i)
    if (registered[i] && clouds[i] && !clouds[i]->empty() && i < views.size() && !views[i].depth.empty()) {
      sample[i] = evenSample(*clouds[i], o.sample_points);
      test[i] = std::make_unique<FreeSpaceTest>(views[i], o.free_space_margin);
    }
  // Each overlapping pair once: the larger of its two directions.
  std::vector<std::vector<std::pair<size_t, double>>> pairs(n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      if (!test[i] || !test[j] || opticalAxisAngleDeg(T[i], T[j]) > o.max_axis_angle_deg) continue;
      const Eigen::Isometry3d T_j_i = T[j].inverse() * T[i];
      const double v = std::max(seenThrough(sample[i], T_j_i, *test[j]), seenThrough(sample[j], T_j_i.inverse(), *test[i]));
      if (v < 0) continue;
      pairs[i].emplace_back(j, v), pairs[j].emplace_back(i, v);
    }
  std::vector<bool> out_of_model(n, false);
  std::vector<ViewDisagreement> dropped;
  for (;;) {
    ViewDisagreement worst;
    worst.view = -1;
    int worst_against = 0;
    for (size_t i = 0; i < n; ++i) {
      if (out_of_model[i] || pairs[i].empty()) continue;
      std::vector<double> v;
      for (const auto& [j, s] : pairs[i])
        if (!out_of_model[j]) v.push_back(s);
      if (v.empty()) continue;
      // Most of its pairs contradicted; the worst is the view with the most contradicting pairs
      // (the one between two of them, not its neighbour with one), then the most seen through.
      const double m = lowerMedian(v);
      const int against = int(std::count_if(v.begin(), v.end(), [&](double x) { return x > o.max_free_space; }));
      if (m > o.max_free_space && (worst.view < 0 || against > worst_against || (against == worst_against && m > worst.free_space)))
        worst = {int(i), m, int(v.size())}, worst_against = against;
    }
    if (worst.view < 0) return dropped;
    out_of_model[size_t(worst.view)] = true;
    dropped.push_back(worst);
  }
}

}  // namespace plantrec
