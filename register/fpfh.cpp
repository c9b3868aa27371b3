#include "register/fpfh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "capture/flat_hash_index.hpp"

namespace plantrec {
namespace {

constexpr int kBins = 11;

// Neighbours within the radius of every point, itself left out (compressed rows: the neighbours
// of i are index[begin[i], begin[i + 1]), with squared distances d2[...]).
struct Neighbourhoods {
  std::vector<uint32_t> begin, index;
  std::vector<float> d2;
};

Neighbourhoods radiusNeighbours(const std::vector<Eigen::Vector3f>& pts, float radius) {
  // Cells of the radius: the neighbours of a point lie in the 27 cells about its own.
  const float inv = 1.f / radius, r2 = radius * radius;
  std::vector<std::pair<uint64_t, uint32_t>> keyed(pts.size());
  auto cellOf = [&](const Eigen::Vector3f& p) {
    return Eigen::Vector3i(int(std::floor(p.x() * inv)), int(std::floor(p.y() * inv)), int(std::floor(p.z() * inv)));
  };
  for (size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3i c = cellOf(pts[i]);
    keyed[i] = {packVoxelKey(c.x(), c.y(), c.z()), uint32_t(i)};
  }
  std::sort(keyed.begin(), keyed.end());
  FlatHashIndex cells;
  std::vector<uint32_t> cell_begin;
  for (size_t b = 0; b < keyed.size();) {
    size_t e = b;
    while (e < keyed.size() && keyed[e].first == keyed[b].first) ++e;
    cells.insert(keyed[b].first, uint32_t(cell_begin.size()));
    cell_begin.push_back(uint32_t(b));
    b = e;
  }
  cell_begin.push_back(uint32_t(keyed.size()));

  // Two passes over the same fixed walk of cells and points: count, then fill in place. The
  // order of each list (and so every sum over it) does not depend on the threads.
  auto walk = [&](size_t i, auto&& visit) {
    const Eigen::Vector3f& p = pts[i];
    const Eigen::Vector3i c = cellOf(p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const uint32_t cell = cells.find(packVoxelKey(c.x() + dx, c.y() + dy, c.z() + dz));
          if (cell == FlatHashIndex::kNone) continue;
          for (uint32_t k = cell_begin[cell]; k < cell_begin[cell + 1]; ++k) {
            const uint32_t j = keyed[k].second;
            const float d2 = (pts[j] - p).squaredNorm();
            if (j != uint32_t(i) && d2 <= r2) visit(j, d2);
          }
        }
  };
  Neighbourhoods n;
  n.begin.assign(pts.size() + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < long(pts.size()); ++i) {
    uint32_t count = 0;
    walk(size_t(i), [&](uint32_t, float) { ++count; });
    n.begin[size_t(i) + 1] = count;
  }
  for (size_t i = 0; i < pts.size(); ++i) n.begin[i + 1] += n.begin[i];
  n.index.resize(n.begin.back());
  n.d2.resize(n.begin.back());
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < long(pts.size()); ++i) {
    uint32_t at = n.begin[size_t(i)];
    walk(size_t(i), [&](uint32_t j, float d2) { n.index[at] = j, n.d2[at] = d2, ++at; });
  }
  return n;
}

int bin(double value, double lo, double hi) {
  return std::clamp(int(std::floor(kBins * (value - lo) / (hi - lo))), 0, kBins - 1);
}

// Rusu's pair features in the Darboux frame (u, v, w) of the point whose normal makes the smaller
// angle with the line between the two: u = n_s, v = d × u / |d × u|, w = u × v, with d the unit
// line from s to t; θ = atan2(w·n_t, u·n_t) ∈ [−π, π], α = v·n_t, φ = u·d ∈ [−1, 1].
bool pairFeatures(const Eigen::Vector3f& p1, const Eigen::Vector3f& n1, const Eigen::Vector3f& p2, const Eigen::Vector3f& n2,
                  float& theta, float& alpha, float& phi) {
  Eigen::Vector3f d = p2 - p1;
  const float len = d.norm();
  if (len == 0) return false;
  d /= len;
  const float a1 = n1.dot(d), a2 = n2.dot(d);
  Eigen::Vector3f u = n1, nt = n2;
  phi = a1;
  // As PCL: compared through acos, which rounds nearly equal angles (both normals across the
  // line, on a flat patch) to a tie, and a tie keeps the order. Cosines further apart than
  // 1e-3 give angles at least that far apart (|acos'| ≥ 1): the order of the cosines decides.
  const float c1 = std::min(1.f, std::abs(a1)), c2 = std::min(1.f, std::abs(a2));
  const bool swap = std::abs(c1 - c2) > 1e-3f ? c1 < c2 : std::acos(c1) > std::acos(c2);
  if (swap) u = n2, nt = n1, d = -d, phi = -a2;
  Eigen::Vector3f v = d.cross(u);
  const float vn = v.norm();
  if (vn == 0) return false;
  v /= vn;
  const Eigen::Vector3f w = u.cross(v);
  alpha = v.dot(nt);
  theta = std::atan2(w.dot(nt), u.dot(nt));
  return std::isfinite(theta) && std::isfinite(alpha) && std::isfinite(phi);
}

}  // namespace

std::vector<Fpfh> fpfhFeatures(const PointCloud& cloud, double radius) {
  const size_t n = cloud.size();
  std::vector<Fpfh> out(n);
  if (n == 0 || !cloud.hasNormals() || !(radius > 0)) return out;
  const Neighbourhoods nb = radiusNeighbours(cloud.points, float(radius));

  // Simplified point feature histogram of every point: its pairs with each neighbour, binned,
  // each pair counting 100 / k.
  std::vector<Fpfh> spfh(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < long(n); ++i) {
    Fpfh& h = spfh[size_t(i)];
    h.fill(0.f);
    const uint32_t b = nb.begin[size_t(i)], e = nb.begin[size_t(i) + 1];
    if (b == e) continue;
    const float incr = 100.f / float(e - b);
    for (uint32_t k = b; k < e; ++k) {
      const uint32_t j = nb.index[k];
      float theta, alpha, phi;
      if (!pairFeatures(cloud.points[size_t(i)], cloud.normals[size_t(i)], cloud.points[j], cloud.normals[j], theta, alpha, phi))
        continue;
      h[size_t(bin(theta, -M_PI, M_PI))] += incr;
      h[size_t(kBins + bin(alpha, -1, 1))] += incr;
      h[size_t(2 * kBins + bin(phi, -1, 1))] += incr;
    }
  }
  // FPFH(p) = Σ_k SPFH(p_k) / d_k² over the neighbours, each of the three histograms scaled to 100.
#pragma omp parallel for schedule(dynamic, 256)
  for (long i = 0; i < long(n); ++i) {
    std::array<double, 33> acc{};
    for (uint32_t k = nb.begin[size_t(i)]; k < nb.begin[size_t(i) + 1]; ++k) {
      if (nb.d2[k] == 0) continue;  // a duplicate of the point
      const double w = 1.0 / nb.d2[k];
      const Fpfh& s = spfh[nb.index[k]];
      for (size_t c = 0; c < 33; ++c) acc[c] += w * s[c];
    }
    Fpfh& f = out[size_t(i)];
    for (int part = 0; part < 3; ++part) {
      double sum = 0;
      for (int c = 0; c < kBins; ++c) sum += acc[size_t(part * kBins + c)];
      const double scale = sum > 0 ? 100.0 / sum : 0.0;
      for (int c = 0; c < kBins; ++c) f[size_t(part * kBins + c)] = float(acc[size_t(part * kBins + c)] * scale);
    }
  }
  return out;
}

}  // namespace plantrec
