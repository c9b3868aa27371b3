// FLANN's single kd-tree (the index PCL's KdTreeFLANN builds: leaves of 15 points, squared
// L2 distances summed in float), searched one query at a time without FLANN's per-query OpenMP
// region. FLANN opens `#pragma omp parallel num_threads(1)` for every single-point search that
// PCL's KdTreeFLANN makes: measured 3.1 M futex calls and 2.0 s of system time in an evaluation
// of 5.8 s (one thread; strace -c), and 2.4 M in one 24-view reconstruction (normals and feature
// matching). The tree, the search and the answers are FLANN's own: the same neighbours, in the
// same order, as PCL's nearestKSearch and sorted radiusSearch (the parity tests).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace plantrec {

class KdTreeSearch {
 public:
  // `rows` points of `dim` floats each, row-major (copied).
  KdTreeSearch(const float* data, size_t rows, int dim);
  // 3-D points (an Eigen::Vector3f is three packed floats), not empty.
  explicit KdTreeSearch(const std::vector<Eigen::Vector3f>& points);
  ~KdTreeSearch();
  KdTreeSearch(KdTreeSearch&&) noexcept;
  KdTreeSearch(const KdTreeSearch&) = delete;
  KdTreeSearch& operator=(const KdTreeSearch&) = delete;
  size_t size() const;
  // The k nearest (fewer if the tree holds fewer), nearest first: indices and squared distances.
  void nearestK(const float* query, int k, std::vector<int>& indices, std::vector<float>& sqr_distances) const;
  // Every point within `radius` (m), nearest first, as PCL's sorted radiusSearch (radius² in float).
  void withinRadius(const float* query, double radius, std::vector<int>& indices, std::vector<float>& sqr_distances) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace plantrec
