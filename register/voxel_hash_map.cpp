#include "register/voxel_hash_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace plantrec {

namespace {

// Squared distances from a query to the faces of its voxel (below and above, per axis), so that
// the squared distance to the box of a neighbouring voxel (dx, dy, dz) is the sum over its axes.
struct FaceDistances {
  float lo[3], hi[3];
  FaceDistances(const Eigen::Vector3f& g, int x, int y, int z, float size2) {
    const float f[3] = {g.x() - float(x), g.y() - float(y), g.z() - float(z)};
    for (int a = 0; a < 3; ++a) lo[a] = f[a] * f[a] * size2, hi[a] = (1 - f[a]) * (1 - f[a]) * size2;
  }
  float toNeighbour(int dx, int dy, int dz) const {
    return (dx < 0 ? lo[0] : dx > 0 ? hi[0] : 0.f) + (dy < 0 ? lo[1] : dy > 0 ? hi[1] : 0.f) +
           (dz < 0 ? lo[2] : dz > 0 ? hi[2] : 0.f);
  }
};

// The 27 offsets of a voxel's neighbourhood, its own first.
const std::array<Eigen::Vector3i, 27> kOffsets = [] {
  std::array<Eigen::Vector3i, 27> o;
  size_t k = 0;
  o[k++] = Eigen::Vector3i::Zero();
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx != 0 || dy != 0 || dz != 0) o[k++] = Eigen::Vector3i(dx, dy, dz);
  return o;
}();

// Voxels next to an occupied one, per occupied voxel: ~3 on a surface (a sheet of voxels
// thickened by one on each side), up to 27 for scattered points; reserved so that the index
// rarely grows.
constexpr size_t kRegionsPerCell = 4;

float inverseRadius(double max_distance) {
  if (!(max_distance > 0)) throw std::invalid_argument("VoxelHashMap: the search radius must be positive");
  return float(1.0 / max_distance);
}

}  // namespace

VoxelHashMap::VoxelHashMap(const std::vector<Eigen::Vector3f>& points, double max_distance, size_t expected_queries)
    : max_distance_(max_distance), cells_(points, inverseRadius(max_distance)) {
  if (expected_queries >= kQueriesPerPointForNeighbours * cells_.sorted.size()) indexNeighbours();
}

VoxelHashMap::VoxelHashMap(const std::vector<Eigen::Vector3f>& points, const std::vector<uint32_t>& label,
                           double max_distance, size_t expected_queries)
    : VoxelHashMap(points, max_distance, expected_queries) {
  if (label.size() != points.size()) throw std::invalid_argument("VoxelHashMap: one label per point");
  const size_t n = cells_.order.size();
  sorted_label_.resize(n), run_end_.resize(n);
  for (size_t k = 0; k < n; ++k) sorted_label_[k] = label[cells_.order[k]];
  // A cell's points are in input order (VoxelCells sorts by voxel, then index): points labelled
  // in input order (view by view) lie in one run per label.
  for (size_t c = 0; c + 1 < cells_.begin.size(); ++c)
    for (uint32_t k = cells_.begin[c], end = cells_.begin[c + 1]; k < end;) {
      uint32_t e = k + 1;
      while (e < end && sorted_label_[e] == sorted_label_[k]) ++e;
      for (uint32_t m = k; m < e; ++m) run_end_[m] = e;
      k = e;
    }
}

// Every voxel within one step of an occupied one gets the list of its occupied neighbours, in a
// compressed row: counted in a first pass, filled in a second; the offset (0, 0, 0) goes first,
// so that a query's own voxel comes first in its list.
void VoxelHashMap::indexNeighbours() {
  const std::vector<Eigen::Vector3i>& cell_voxels = cells_.voxels;
  const size_t cells = cell_voxels.size();
  regions_.reserve(kRegionsPerCell * cells);
  std::vector<uint32_t> count, region_of(kOffsets.size() * cells);  // the voxel that sees cell c at offset d
  for (size_t d = 0; d < kOffsets.size(); ++d)
    for (size_t c = 0; c < cells; ++c) {
      const Eigen::Vector3i q = cell_voxels[c] - kOffsets[d];
      const uint32_t r = regions_.insert(key(q.x(), q.y(), q.z()), uint32_t(count.size()));
      if (r == count.size()) count.push_back(0);
      ++count[r];
      region_of[d * cells + c] = r;
    }
  near_begin_.assign(count.size() + 1, 0);
  for (size_t r = 0; r < count.size(); ++r) near_begin_[r + 1] = near_begin_[r] + count[r];
  neighbours_.resize(near_begin_.back());
  std::vector<uint32_t> cursor(near_begin_.begin(), near_begin_.end() - 1);
  for (size_t d = 0; d < kOffsets.size(); ++d)
    for (size_t c = 0; c < cells; ++c)
      neighbours_[cursor[region_of[d * cells + c]]++] = {uint32_t(c), int8_t(kOffsets[d].x()), int8_t(kOffsets[d].y()),
                                                         int8_t(kOffsets[d].z())};
}

template <typename Skip, typename Visit>
void VoxelHashMap::forEachNeighbour(int x, int y, int z, const Skip& skip, const Visit& visit) const {
  if (!near_begin_.empty()) {  // the index: one lookup
    const uint32_t r = regions_.find(key(x, y, z));
    if (r == FlatHashIndex::kNone) return;  // no point within one voxel
    for (uint32_t k = near_begin_[r]; k < near_begin_[r + 1]; ++k) {
      const Neighbour& n = neighbours_[k];
      if (!skip(n.dx, n.dy, n.dz)) visit(n.cell);
    }
    return;
  }
  for (const Eigen::Vector3i& d : kOffsets) {  // a lookup per voxel the test leaves
    if (skip(d.x(), d.y(), d.z())) continue;
    const uint32_t c = cells_.find({x + d.x(), y + d.y(), z + d.z()});
    if (c != FlatHashIndex::kNone) visit(c);
  }
}

// The nearest point within the radius among those `skip_from` lets count.
template <typename Skip>
int VoxelHashMap::nearestAccepted(const Eigen::Vector3f& q, const Skip& skip_from, float* d2_out) const {
  const Eigen::Vector3f g = q * cells_.inv;
  const int x = int(std::floor(g.x())), y = int(std::floor(g.y())), z = int(std::floor(g.z()));
  float best = float(max_distance_ * max_distance_);
  const FaceDistances faces(g, x, y, z, best);
  int best_i = -1;
  // A voxel whose box is farther than the best point so far cannot hold a nearer one (q's own
  // voxel, first, is at 0: its nearest point usually rules out most of the others).
  // `skip_from(k)`: k for a point that counts, else the first point past the run it begins.
  auto farther = [&](int dx, int dy, int dz) { return faces.toNeighbour(dx, dy, dz) > best * 1.0001f; };
  auto visit = [&](uint32_t cell) {
    for (uint32_t k = cells_.begin[cell], end = cells_.begin[cell + 1]; k < end; ++k) {
      if (const uint32_t past = skip_from(k); past != k) {  // a run of points not asked for
        k = past - 1;
        continue;
      }
      const float d2 = (cells_.sorted[k] - q).squaredNorm();
      if (d2 > best) continue;
      const uint32_t i = cells_.order[k];
      // Ties go to the lower index, so the answer does not depend on the visiting order.
      if (d2 < best || (best_i >= 0 && int(i) < best_i)) best = d2, best_i = int(i);
    }
  };
  forEachNeighbour(x, y, z, farther, visit);
  if (d2_out) *d2_out = best;
  return best_i;
}

int VoxelHashMap::nearest(const Eigen::Vector3f& q, float* d2) const {
  return nearestAccepted(q, [](uint32_t k) { return k; }, d2);
}

int VoxelHashMap::nearest(const Eigen::Vector3f& q, const std::vector<uint8_t>& allowed, float* d2) const {
  if (sorted_label_.empty() && !cells_.sorted.empty()) throw std::logic_error("VoxelHashMap: built without labels");
  return nearestAccepted(q, [&](uint32_t k) { return allowed[sorted_label_[k]] ? k : run_end_[k]; }, d2);
}

bool VoxelHashMap::hasNeighbour(const Eigen::Vector3f& q) const {
  const Eigen::Vector3f g = q * cells_.inv;
  const int x = int(std::floor(g.x())), y = int(std::floor(g.y())), z = int(std::floor(g.z()));
  const float r2 = float(max_distance_ * max_distance_);
  const FaceDistances faces(g, x, y, z, r2);
  bool found = false;
  // Voxels farther than the radius are left out, and all once a point is found.
  auto done = [&](int dx, int dy, int dz) { return found || faces.toNeighbour(dx, dy, dz) > r2 * 1.0001f; };
  auto visit = [&](uint32_t cell) {
    for (uint32_t k = cells_.begin[cell]; k < cells_.begin[cell + 1] && !found; ++k)
      found = (cells_.sorted[k] - q).squaredNorm() <= r2;
  };
  forEachNeighbour(x, y, z, done, visit);
  return found;
}

}  // namespace plantrec
