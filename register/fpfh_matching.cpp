#include "register/fpfh_matching.hpp"

#include <pcl/features/fpfh_omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "capture/pcl_bridge.hpp"

namespace plantrec {
namespace {

pcl::PointCloud<pcl::FPFHSignature33>::Ptr toPcl(const std::vector<Fpfh>& f) {
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr c(new pcl::PointCloud<pcl::FPFHSignature33>);
  c->resize(f.size());
  for (size_t i = 0; i < f.size(); ++i) std::copy(f[i].begin(), f[i].end(), c->points[i].histogram);
  return c;
}

// Nearest (and second nearest) target feature of each source feature (of those `wanted`, when
// given): exact kd-tree search.
void nearestFeatures(const std::vector<Fpfh>& from, const std::vector<Fpfh>& to, std::vector<int>& nn,
                     std::vector<float>& ratio, const std::vector<bool>* wanted = nullptr) {
  nn.assign(from.size(), -1);
  ratio.assign(from.size(), 1.f);
  if (to.empty()) return;
  pcl::KdTreeFLANN<pcl::FPFHSignature33> tree;
  tree.setInputCloud(toPcl(to));
  const auto query = toPcl(from);
  const int k = to.size() > 1 ? 2 : 1;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < long(from.size()); ++i) {
    if (wanted && !(*wanted)[size_t(i)]) continue;
    pcl::Indices idx(static_cast<size_t>(k));
    std::vector<float> d2(static_cast<size_t>(k));
    if (tree.nearestKSearch(query->points[size_t(i)], k, idx, d2) < 1) continue;
    nn[size_t(i)] = idx[0];
    if (k == 2 && d2[1] > 0) ratio[size_t(i)] = std::sqrt(d2[0] / d2[1]);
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
