#include "register/fpfh_matching.hpp"

#include <pcl/features/fpfh_omp.h>
#include <pcl/search/kdtree.h>

#include <cmath>
#include <tuple>

#include "capture/kd_tree_search.hpp"
#include "capture/pcl_bridge.hpp"

namespace plantrec {
namespace {

// Nearest (and second nearest) target feature of each source feature (of those `wanted`, when
// given): exact kd-tree search (FLANN's, as PCL's KdTreeFLANN builds it; the features are finite).
void nearestFeatures(const std::vector<Fpfh>& from, const std::vector<Fpfh>& to, std::vector<int>& nn,
                     std::vector<float>& ratio, const std::vector<bool>* wanted = nullptr) {
  nn.assign(from.size(), -1);
  ratio.assign(from.size(), 1.f);
  if (to.empty()) return;
  const KdTreeSearch tree(to.front().data(), to.size(), int(std::tuple_size<Fpfh>::value));
  const int k = to.size() > 1 ? 2 : 1;
#pragma omp parallel
  {
    std::vector<int> idx;
    std::vector<float> d2;
#pragma omp for schedule(static)
    for (long i = 0; i < long(from.size()); ++i) {
      if (wanted && !(*wanted)[size_t(i)]) continue;
      tree.nearestK(from[size_t(i)].data(), k, idx, d2);
      if (idx.empty()) continue;
      nn[size_t(i)] = idx[0];
      if (k == 2 && d2[1] > 0) ratio[size_t(i)] = std::sqrt(d2[0] / d2[1]);
    }
  }
}

}  // namespace

std::vector<Fpfh> pclFpfh(const PointCloud& keypoints, const PointCloud& surface, double radius) {
  std::vector<Fpfh> out(keypoints.size());
  if (keypoints.empty() || surface.empty()) return out;
  pcl::FPFHEstimationOMP<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> est;
  auto kp = detail::toPclPointNormal(keypoints);
  auto sf = detail::toPclPointNormal(surface);
  est.setInputCloud(kp);
  est.setSearchSurface(sf);
  est.setInputNormals(sf);
  est.setSearchMethod(pcl::search::KdTree<pcl::PointNormal>::Ptr(new pcl::search::KdTree<pcl::PointNormal>));
  est.setRadiusSearch(radius);
  pcl::PointCloud<pcl::FPFHSignature33> f;
  est.compute(f);
  for (size_t i = 0; i < out.size(); ++i) {
    for (int k = 0; k < 33; ++k) out[i][size_t(k)] = std::isfinite(f.points[i].histogram[k]) ? f.points[i].histogram[k] : 0.f;
  }
  return out;
}

std::vector<std::pair<int, int>> matchFeatures(const std::vector<Fpfh>& source, const std::vector<Fpfh>& target,
                                               FeatureMatching matching, double max_ratio) {
  const bool mutual = matching == FeatureMatching::Mutual;
  std::vector<int> s2t, t2s;
  std::vector<float> ratio, unused;
  nearestFeatures(source, target, s2t, ratio);
  if (mutual) {
    // Only targets that are some source's nearest can make a mutual pair: only they are asked.
    std::vector<bool> hit(target.size(), false);
    for (int j : s2t)
      if (j >= 0) hit[size_t(j)] = true;
    nearestFeatures(target, source, t2s, unused, &hit);
  }
  std::vector<std::pair<int, int>> pairs;
  for (size_t i = 0; i < source.size(); ++i) {
    const int j = s2t[i];
    if (j < 0 || ratio[i] > max_ratio) continue;
    if (mutual && t2s[size_t(j)] != int(i)) continue;
    pairs.emplace_back(int(i), j);
  }
  return pairs;
}

}  // namespace plantrec
