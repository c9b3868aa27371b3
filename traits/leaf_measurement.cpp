#include "traits/leaf_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "capture/flat_hash_index.hpp"
#include "traits/organ_segmentation.hpp"

namespace plantrec {
namespace {

constexpr double kVoxel = 0.005;         // m: graph nodes (the cloud is at 2 mm; 5 mm keeps a blade one node thick)
constexpr int kReach = 2;                // voxels: edges reach ±2 voxels (10–17 mm), across the clusters' 12 mm gaps
constexpr double kWidthBin = 0.01;       // m of midrib per width slice
constexpr double kAcrossStrip = 0.005;   // m: strips across the blade whose mean offsets trace its section
constexpr double kMinCosine = 0.3;       // an upright leaf's cut part is taken at most 3.3x its horizontal gap
constexpr double kInclinationRun = 0.05; // m of midrib the inclination is taken over (or a third of the leaf)

struct LeafGraph {
  std::vector<Eigen::Vector3d> node;          // voxel centroids
  std::vector<std::vector<std::pair<uint32_t, double>>> edges;
};

LeafGraph buildGraph(const PointCloud& leaf) {
  LeafGraph g;
  FlatHashIndex index;
  std::vector<Eigen::Vector3i> coords;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (const auto& p : leaf.points) {
    const Eigen::Vector3i c = (p.cast<double>() / kVoxel).array().floor().cast<int>();
    const uint32_t id = index.insert(packVoxelKey(c.x(), c.y(), c.z()), uint32_t(coords.size()));
    if (id == coords.size()) coords.push_back(c), sum.emplace_back(Eigen::Vector3d::Zero()), count.push_back(0);
    sum[id] += p.cast<double>(), ++count[id];
  }
  for (size_t v = 0; v < coords.size(); ++v) g.node.push_back(sum[v] / count[v]);
  g.edges.resize(coords.size());
  for (uint32_t v = 0; v < coords.size(); ++v)
    for (int dz = -kReach; dz <= kReach; ++dz)
      for (int dy = -kReach; dy <= kReach; ++dy)
        for (int dx = -kReach; dx <= kReach; ++dx) {
          const Eigen::Vector3i n = coords[v] + Eigen::Vector3i(dx, dy, dz);
          const uint32_t w = index.find(packVoxelKey(n.x(), n.y(), n.z()));
          if (w != FlatHashIndex::kNone && w != v) g.edges[v].emplace_back(w, (g.node[v] - g.node[w]).norm());
        }
  return g;
}

// Dijkstra from `source`: distances and parents.
void geodesics(const LeafGraph& g, uint32_t source, std::vector<double>& dist, std::vector<uint32_t>& parent) {
  dist.assign(g.node.size(), std::numeric_limits<double>::infinity());
  parent.assign(g.node.size(), source);
  using Item = std::pair<double, uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[source] = 0;
  queue.emplace(0.0, source);
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > dist[v]) continue;
    for (const auto& [w, len] : g.edges[v])
      if (d + len < dist[w]) dist[w] = d + len, parent[w] = v, queue.emplace(dist[w], w);
  }
}

// The midrib from the insertion to the tip, with arc length.
struct Midrib {
  std::vector<Eigen::Vector3d> point;
  std::vector<double> s;
  Eigen::Vector3d at(double arc) const {
    const size_t k = size_t(std::lower_bound(s.begin(), s.end(), arc) - s.begin());
    return point[std::min(k, point.size() - 1)];
  }
};

Midrib tracePath(const LeafGraph& g, const std::vector<uint32_t>& parent, uint32_t source, uint32_t tip) {
  Midrib m;
  std::vector<uint32_t> path;
  for (uint32_t v = tip; v != source; v = parent[v]) path.push_back(v);
  path.push_back(source);
  std::reverse(path.begin(), path.end());
  double s = 0;
  for (size_t k = 0; k < path.size(); ++k) {
    if (k) s += (g.node[path[k]] - g.node[path[k - 1]]).norm();
    m.point.push_back(g.node[path[k]]), m.s.push_back(s);
  }
  return m;
}

// The blade's width across one slice, unfolded: the offsets from the midrib averaged in strips of
// kAcrossStrip along the widest direction u, and the length of the polyline through the strips'
// means plus the half strips beyond its ends — a folded or curled blade (maize, sugarcane fold
// along the midrib) is wider than its chord.
double widthAcross(const std::vector<Eigen::Vector3d>& offsets, const Eigen::Vector3d& u) {
  double lo = 0, hi = 0;
  for (const auto& d : offsets) lo = std::min(lo, u.dot(d)), hi = std::max(hi, u.dot(d));
  const int strips = int(std::ceil((hi - lo) / kAcrossStrip));
  if (strips < 3) return hi - lo;
  std::vector<Eigen::Vector3d> sum(size_t(strips), Eigen::Vector3d::Zero());
  std::vector<int> count(size_t(strips), 0);
  for (const auto& d : offsets) {
    const size_t k = std::min(size_t(strips - 1), size_t((u.dot(d) - lo) / kAcrossStrip));
    sum[k] += d, ++count[k];
  }
  std::vector<Eigen::Vector3d> mean;
  for (size_t k = 0; k < sum.size(); ++k)
    if (count[k]) mean.push_back(sum[k] / count[k]);
  double length = (u.dot(mean.front()) - lo) + (hi - u.dot(mean.back()));
  for (size_t k = 1; k < mean.size(); ++k) length += (mean[k] - mean[k - 1]).norm();
  return length;
}

// Width across the midrib per kWidthBin of its length: each point (not node: a voxel centroid at
// the blade's edge lies up to half a voxel inside it) goes to its nearest midrib point; the bin's width is the spread of the nodes' offsets along the widest direction
// perpendicular to the midrib. Empty bins take the width of the bins about them.
std::vector<double> widthsAlong(const PointCloud& leaf, const Midrib& m) {
  const size_t bins = size_t(std::ceil(std::max(m.s.back(), kWidthBin) / kWidthBin));
  std::vector<std::vector<Eigen::Vector3d>> offsets(bins);
  for (const auto& pf : leaf.points) {
    const Eigen::Vector3d p = pf.cast<double>();
    size_t best = 0;
    for (size_t k = 1; k < m.point.size(); ++k)
      if ((m.point[k] - p).squaredNorm() < (m.point[best] - p).squaredNorm()) best = k;
    const size_t a = best ? best - 1 : 0, b = std::min(best + 1, m.point.size() - 1);
    const Eigen::Vector3d t = (m.point[b] - m.point[a]).normalized();
    Eigen::Vector3d d = p - m.point[best];
    if (t.allFinite()) d -= d.dot(t) * t;
    offsets[std::min(bins - 1, size_t(m.s[best] / kWidthBin))].push_back(d);
  }
  std::vector<double> w(bins, -1);
  for (size_t k = 0; k < bins; ++k) {
    if (offsets[k].empty()) continue;
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (const auto& d : offsets[k])
      if (d.norm() > u.norm()) u = d;
    if (u.norm() < 1e-9) {
      w[k] = 0;
      continue;
    }
    w[k] = widthAcross(offsets[k], u.normalized());
  }
  for (size_t k = 0; k < bins; ++k)
    if (w[k] < 0) {
      size_t a = k, b = k;
      while (a > 0 && w[a] < 0) --a;
      while (b + 1 < bins && w[b] < 0) ++b;
      w[k] = 0.5 * (std::max(0.0, w[a]) + std::max(0.0, w[b]));
    }
  return w;
}

}  // namespace

LeafMeasurement measureLeaf(const PointCloud& leaf, const StemLine& stem, double reference_z) {
  LeafMeasurement out;
  if (leaf.empty()) return out;
  const LeafGraph g = buildGraph(leaf);
  // Where it leaves the stem: the node nearest the stem's centre line.
  uint32_t source = 0;
  auto off_stem = [&](const Eigen::Vector3d& p) { return (p.head<2>() - stem.at(p.z()).head<2>()).norm(); };
  for (uint32_t v = 1; v < g.node.size(); ++v)
    if (off_stem(g.node[v]) < off_stem(g.node[source])) source = v;
  std::vector<double> dist;
  std::vector<uint32_t> parent;
  geodesics(g, source, dist, parent);
  uint32_t tip = source;
  for (uint32_t v = 0; v < g.node.size(); ++v)
    if (std::isfinite(dist[v]) && dist[v] > dist[tip]) tip = v;
  const Midrib m = tracePath(g, parent, source, tip);
  const std::vector<double> w = widthsAlong(leaf, m);
  for (double x : w) out.max_width = std::max(out.max_width, x), out.area += x * kWidthBin;
  out.insertion = g.node[source], out.tip = g.node[tip];
  const Eigen::Vector3d first = m.at(std::min(kInclinationRun, m.s.back() / 3)) - out.insertion;
  const double inclination = std::atan2(first.z(), first.head<2>().norm());
  out.inclination_deg = inclination * 180 / M_PI;
  // The part the stem cut took: from the stem's surface to the first node, straight on at the
  // leaf's inclination — its length, its area at the first slice's width, and the insertion
  // that much lower.
  const double gap = std::max(0.0, off_stem(g.node[source]) - stem.radius);
  const double cut_length = gap / std::max(kMinCosine, std::cos(inclination));
  out.length = m.s.back() + cut_length;
  out.area += cut_length * w.front();
  out.insertion_height = out.insertion.z() - cut_length * std::sin(inclination) - reference_z;
  const Eigen::Vector3d out_dir = m.at(m.s.back() / 2) - stem.at(out.insertion.z());
  double az = std::atan2(out_dir.y(), out_dir.x()) * 180 / M_PI;
  out.azimuth_deg = az < 0 ? az + 360 : az;
  return out;
}

}  // namespace plantrec
