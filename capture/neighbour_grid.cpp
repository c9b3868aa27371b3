#include "capture/neighbour_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace plantrec {
namespace {

// The first cell size tried: the point spacing of a view on a 2 mm grid is a few millimetres.
constexpr float kFirstCell = 0.01f;
// The size is set so that a cell holds about k / kPointsPerCellShare points (measured: 1.5, 2,
// 3, 4, 6 on a clean and a daylight view, k = 50, and a fused cloud, k = 20; 3 the fastest).
constexpr double kPointsPerCellShare = 3;
// Shells searched cell by cell with their gaps tabled (Gaps); beyond, shells go on cell by cell
// while the cube they span holds fewer cells than the grid has occupied ones — past that, a
// query whose k-th neighbour lies farther still (an outlier) scans the occupied cells instead
// (visitFarCells). Scanning them at once past the tabled shells made a sparse region's every
// query a scan of the whole grid: 12 daylight-greenhouse views preprocessed with their floor and
// the hall within range (--keep-plane), load + preprocess 5.85 -> 4.88 s.
constexpr int kNearShells = 3;
// Distances compared against a bound computed in float are trusted only this far inside it.
constexpr float kBelowBound = 1 - 1e-4f;

float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  float d = dx * dx;  // as FLANN's L2_Simple: 0 + dx², then + dy², then + dz², in float
  d += dy * dy;
  d += dz * dz;
  return d;
}

// Mean points per occupied cell of size `cell`.
double meanOccupancy(const std::vector<Eigen::Vector3f>& points, float cell) {
  FlatHashIndex seen;
  const float inv = 1.f / cell;
  for (const auto& p : points)
    seen.insert(packVoxelKey(int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv))), 0);
  return seen.size() > 0 ? double(points.size()) / double(seen.size()) : 1.0;
}

// Cuts the candidates down to the k smallest (unordered); returns whether there are k, the
// largest of them then last.
bool keepSmallest(std::vector<float>& d2, size_t k) {
  if (d2.size() < k) return false;
  std::nth_element(d2.begin(), d2.begin() + std::ptrdiff_t(k - 1), d2.end());
  d2.resize(k);
  std::swap(*std::max_element(d2.begin(), d2.end()), d2.back());
  return true;
}

// The squared gap along one axis between a query at place f in its cell, f in [0, 1), and the
// cells d steps away (0 for its own).
float squaredGap(float f, int d, float cell) {
  const float gap = d > 0 ? (float(d) - f) * cell : d < 0 ? (float(-d) - 1 + f) * cell : 0.f;
  return std::max(gap, 0.f) * std::max(gap, 0.f);
}

// Occupancy grows with the cell's area on a surface: one measurement sets the size.
float cellSize(const std::vector<Eigen::Vector3f>& points, int k) {
  const double m = meanOccupancy(points, kFirstCell);
  return float(kFirstCell * std::sqrt(std::max(1.0, double(k) / kPointsPerCellShare) / m));
}

}  // namespace

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, int k)
    : cell_(cellSize(points, k)), cells_(points, 1.f / cell_), points_(points) {}

// The squared gaps between a query and the cells d steps away along each axis: the squared
// distance to a cell's box is the sum over its three offsets (no point of a farther box can be
// nearer), so a search skips boxes, and whole rows of them, with two additions.
struct NeighbourGrid::Gaps {
  static constexpr int R = kNearShells;
  std::array<float, 2 * R + 1> g[3];  // g[a][R + d], d in [-R, R]
  Gaps(const Eigen::Vector3f& q, const Eigen::Vector3i& c, float cell, float inv) {
    for (int a = 0; a < 3; ++a) {
      const float f = q[a] * inv - float(c[a]);  // the query's place in its cell, in [0, 1)
      for (int d = -R; d <= R; ++d) g[a][size_t(R + d)] = squaredGap(f, d, cell);
    }
  }
  float operator()(int a, int d) const { return g[a][size_t(R + d)]; }
};

// The same gaps for any shell, computed when asked (the shells past the tabled ones).
struct NeighbourGrid::FarGaps {
  Eigen::Vector3f f;  // the query's place in its cell, in [0, 1) along each axis
  float cell;
  FarGaps(const Eigen::Vector3f& q, const Eigen::Vector3i& c, float cell_size, float inv) : cell(cell_size) {
    for (int a = 0; a < 3; ++a) f[a] = q[a] * inv - float(c[a]);
  }
  float operator()(int a, int d) const { return squaredGap(f[a], d, cell); }
};

void NeighbourGrid::kNearestSquaredDistances(size_t i, int k, std::vector<float>& d2) const {
  d2.clear();
  const size_t want = std::min(size_t(std::max(k, 0)), points_.size());
  if (want == 0) return;
  const Eigen::Vector3f& q = points_[i];
  const Eigen::Vector3i c = cells_.voxelOf(q);
  const Gaps gaps(q, c, cell_, cells_.inv);
  float kth = std::numeric_limits<float>::infinity();  // the k-th distance so far
  // Shell R holds no point nearer than its nearest box: R − 1 + f cells along one axis. Returns
  // whether the k found so far are the k nearest.
  auto searchShell = [&](int R, const auto& g) {
    const float nearest_box = std::min({g(0, -R), g(0, R), g(1, -R), g(1, R), g(2, -R), g(2, R)});
    if (d2.size() == want && kth < kBelowBound * nearest_box) return true;
    visitShell(q, c, R, g, kth, d2);
    if (keepSmallest(d2, want)) kth = d2.back();
    return false;
  };
  int R = 0;
  for (; R <= kNearShells; ++R)
    if (searchShell(R, gaps)) return std::sort(d2.begin(), d2.end());
  const FarGaps far_gaps(q, c, cell_, cells_.inv);
  for (; double(2 * R + 1) * (2 * R + 1) * (2 * R + 1) < double(cells_.size()); ++R)
    if (searchShell(R, far_gaps)) return std::sort(d2.begin(), d2.end());
  visitFarCells(q, c, R, want, d2);
  std::sort(d2.begin(), d2.end());
}

// The cells of shell R (max(|dx|, |dy|, |dz|) = R) whose boxes are nearer than `kth`.
template <typename GapsOf>
void NeighbourGrid::visitShell(const Eigen::Vector3f& q, const Eigen::Vector3i& c, int R, const GapsOf& gaps, float kth,
                               std::vector<float>& d2) const {
  const float reach = kth / kBelowBound;
  auto visitAt = [&](int dx, int dy, int dz, float box2) {
    if (box2 > reach) return;
    const uint32_t cell = cells_.find({c.x() + dx, c.y() + dy, c.z() + dz});
    if (cell != FlatHashIndex::kNone) visitCell(q, cell, d2);
  };
  for (int dx = -R; dx <= R; ++dx) {
    const float gx = gaps(0, dx);
    if (gx > reach) continue;
    for (int dy = -R; dy <= R; ++dy) {
      const float gxy = gx + gaps(1, dy);
      if (gxy > reach) continue;
      if (std::abs(dx) == R || std::abs(dy) == R) {
        for (int dz = -R; dz <= R; ++dz) visitAt(dx, dy, dz, gxy + gaps(2, dz));
      } else if (R > 0) {
        visitAt(dx, dy, -R, gxy + gaps(2, -R));
        visitAt(dx, dy, R, gxy + gaps(2, R));
      }
    }
  }
}

// A query far from the others (an outlier: the filter's subject) past the near shells: every
// occupied cell beyond them, unless its box is farther than the k-th point so far (the
// candidates cut to the k nearest whenever they reach twice as many).
void NeighbourGrid::visitFarCells(const Eigen::Vector3f& q, const Eigen::Vector3i& c, int R, size_t want,
                                  std::vector<float>& d2) const {
  float kth = keepSmallest(d2, want) ? d2.back() : std::numeric_limits<float>::infinity();
  for (size_t cell = 0; cell < cells_.size(); ++cell) {
    if ((cells_.voxels[cell] - c).cwiseAbs().maxCoeff() < R) continue;  // seen in a near shell
    if (boxDistance2(q, cells_.voxels[cell]) * kBelowBound > kth) continue;
    visitCell(q, uint32_t(cell), d2);
    if (d2.size() >= 2 * want && keepSmallest(d2, want)) kth = d2.back();
  }
  keepSmallest(d2, want);
}

void NeighbourGrid::visitCell(const Eigen::Vector3f& q, uint32_t cell, std::vector<float>& d2) const {
  for (uint32_t p = cells_.begin[cell]; p < cells_.begin[cell + 1]; ++p) d2.push_back(squaredDistance(q, cells_.sorted[p]));
}

float NeighbourGrid::boxDistance2(const Eigen::Vector3f& q, const Eigen::Vector3i& v) const {
  float box2 = 0;
  for (int a = 0; a < 3; ++a) {
    const float lo = float(v[a]) * cell_, gap = std::max(0.f, std::max(lo - q[a], q[a] - (lo + cell_)));
    box2 += gap * gap;
  }
  return box2;
}

}  // namespace plantrec
