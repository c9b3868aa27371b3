#include "capture/kd_tree_search.hpp"

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/result_set.h>

#include <algorithm>

namespace plantrec {
namespace {

using Distance = flann::L2_Simple<float>;
using Index = flann::KDTreeSingleIndex<Distance>;
constexpr int kLeafMaxSize = 15;  // PCL's KdTreeFLANN: flann::KDTreeSingleIndexParams(15)
// FLANN's knnSearch keeps the k best in a plain sorted array up to this k, in a heap above it.
constexpr int kHeapAbove = 250;   // flann::KNN_HEAP_THRESHOLD

// Copies a result set's first n answers (sorted) into int indices, as PCL's searches return them
// (FLANN writes size_t: a buffer per thread, not an allocation per query).
template <typename ResultSet>
void copyResults(ResultSet& result, size_t n, std::vector<int>& indices, std::vector<float>& d2) {
  thread_local std::vector<size_t> idx;
  idx.resize(n);
  d2.resize(n);
  if (n > 0) result.copy(idx.data(), d2.data(), n, true);
  indices.assign(idx.begin(), idx.end());
}

}  // namespace

struct KdTreeSearch::Impl {
  std::vector<float> data;
  Index index;
  Impl(const float* d, size_t rows, int dim)
      : data(d, d + rows * size_t(dim)),
        index(flann::Matrix<float>(data.data(), rows, size_t(dim)), flann::KDTreeSingleIndexParams(kLeafMaxSize)) {
    index.buildIndex();
  }
};

KdTreeSearch::KdTreeSearch(const float* data, size_t rows, int dim) : impl_(std::make_unique<Impl>(data, rows, dim)) {}
static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "Vector3f rows must be packed");
KdTreeSearch::KdTreeSearch(const std::vector<Eigen::Vector3f>& points) : KdTreeSearch(points.front().data(), points.size(), 3) {}
KdTreeSearch::~KdTreeSearch() = default;
KdTreeSearch::KdTreeSearch(KdTreeSearch&&) noexcept = default;

size_t KdTreeSearch::size() const { return impl_->index.size(); }

void KdTreeSearch::nearestK(const float* query, int k, std::vector<int>& indices, std::vector<float>& d2) const {
  const size_t want = std::min(size_t(std::max(k, 0)), size());
  indices.clear(), d2.clear();
  if (want == 0) return;
  const flann::SearchParams params(-1, 0);  // PCL's param_k_: exact, sorted
  if (int(want) > kHeapAbove) {
    flann::KNNResultSet2<float> result(want);
    impl_->index.findNeighbors(result, query, params);
    copyResults(result, std::min(result.size(), want), indices, d2);
  } else {
    flann::KNNSimpleResultSet<float> result(want);
    impl_->index.findNeighbors(result, query, params);
    copyResults(result, std::min(result.size(), want), indices, d2);
  }
}

void KdTreeSearch::withinRadius(const float* query, double radius, std::vector<int>& indices, std::vector<float>& d2) const {
  const flann::SearchParams params(-1, 0, true);  // PCL's param_radius_ (sorted), every neighbour
  flann::RadiusResultSet<float> result(float(radius * radius));
  impl_->index.findNeighbors(result, query, params);
  copyResults(result, result.size(), indices, d2);
}

}  // namespace plantrec
