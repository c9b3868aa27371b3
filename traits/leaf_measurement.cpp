#include "traits/leaf_measurement.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "traits/organ_segmentation.hpp"
#include "traits/voxel_graph.hpp"

namespace plantrec {
namespace {

constexpr double kVoxel = 0.005;         // m: graph nodes (the cloud is at 2 mm; 5 mm keeps a blade one node thick)
constexpr int kReach = 2;                // voxels: edges reach ±2 voxels (10–17 mm), across the clusters' 12 mm gaps
constexpr double kWidthBin = 0.01;       // m of midrib per width slice
constexpr double kAcrossStrip = 0.005;   // m: strips across the blade whose mean offsets trace its section
constexpr double kEdgeWindow = 0.003;    // m: the window the density at a blade's edge is counted in
constexpr size_t kOuterShareInverse = 20; // the blade's inner density from all but its outer 1/20 each side
constexpr double kMinCosine = 0.3;       // an upright leaf's cut part is taken at most 3.3x its horizontal gap
constexpr double kInclinationRun = 0.05; // m of midrib the inclination is taken over (or a third of the leaf)
// A petiole: the midrib's first part narrower than this share of the blade's widest, for at least
// kMinPetiole. Our generator's grass blades are 0.55 of their widest at the base
// (sim/plant_generator.cpp, grassBladeWidth); a 2–3 mm petiole is under 0.1 of a 4–6 cm blade.
constexpr double kPetioleWidthShare = 0.25;
constexpr double kMinPetiole = 0.01;     // m
constexpr double kCutSlack = 0.01;       // m beyond the stem's cut where a leaf seen to the stem starts (two graph voxels)

// The midrib from the insertion to the tip, with arc length.
struct Midrib {
  std::vector<Eigen::Vector3d> point;
  std::vector<double> s;
  Eigen::Vector3d at(double arc) const {
    const size_t k = size_t(std::lower_bound(s.begin(), s.end(), arc) - s.begin());
    return point[std::min(k, point.size() - 1)];
  }
};

Midrib tracePath(const VoxelGraph& g, const std::vector<uint32_t>& parent, uint32_t source, uint32_t tip) {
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

// Where the blade's edges lie along u: where the points' density, counted over a kEdgeWindow
// sliding in from either end, first reaches half the blade's inner density (that of its middle
// 90 %) — the half-height of an edge blurred by the scatter (the views' noise and residual
// misalignment, flying pixels at the rim), where the extremes lie 2–3 scatter widths beyond it.
std::pair<double, double> bladeEdges(std::vector<double> a) {
  std::sort(a.begin(), a.end());
  const size_t n = a.size(), k = n / kOuterShareInverse;
  const double inner = a[n - 1 - k] - a[k];
  if (!(inner > kEdgeWindow)) return {a.front(), a.back()};
  const double half = 0.5 * double(n - 2 * k) / inner * kEdgeWindow;  // points a window holds at half density
  auto from = [&](auto begin, auto end, double sign) {
    for (auto it = begin, jt = begin; it != end; ++it) {
      while (jt != end && sign * (*jt - *it) < kEdgeWindow) ++jt;
      if (double(jt - it) >= half) return *it;
    }
    return *begin;
  };
  return {from(a.begin(), a.end(), 1.0), from(a.rbegin(), a.rend(), -1.0)};
}

// The strips' means smoothed over three, [1 2 1] / 4; the ends stay.
std::vector<Eigen::Vector3d> smoothed(const std::vector<Eigen::Vector3d>& m) {
  std::vector<Eigen::Vector3d> out = m;
  for (size_t k = 1; k + 1 < m.size(); ++k) out[k] = 0.25 * m[k - 1] + 0.5 * m[k] + 0.25 * m[k + 1];
  return out;
}

// The blade's width across one slice, unfolded: the offsets from the midrib averaged in strips of
// kAcrossStrip along the widest direction u, and the length of the polyline through the strips'
// means plus the half strips beyond its ends (bladeEdges) — a folded or curled blade (maize,
// sugarcane fold along the midrib) is wider than its chord. The means are smoothed over three
// strips first: a fused cloud samples the curved blade unevenly, and the polyline through raw
// means zigzags (+1.2–3.4 mm of mean leaf width on six grass reconstructions of 24 views).
double widthAcross(const std::vector<Eigen::Vector3d>& offsets, const Eigen::Vector3d& u) {
  std::vector<double> along;
  for (const auto& d : offsets) along.push_back(u.dot(d));
  auto [lo, hi] = bladeEdges(along);
  lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  const int strips = int(std::ceil((hi - lo) / kAcrossStrip));
  if (strips < 3) return hi - lo;
  std::vector<Eigen::Vector3d> sum(size_t(strips), Eigen::Vector3d::Zero());
  std::vector<int> count(size_t(strips), 0);
  for (const auto& d : offsets) {
    const size_t k = size_t(std::clamp((u.dot(d) - lo) / kAcrossStrip, 0.0, double(strips - 1)));  // beyond the edges: the outer strips
    sum[k] += d, ++count[k];
  }
  std::vector<Eigen::Vector3d> mean;
  for (size_t k = 0; k < sum.size(); ++k)
    if (count[k]) mean.push_back(sum[k] / count[k]);
  mean = smoothed(mean);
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

// The width bins of a petiole at the midrib's start (0: none, the blade starts at the stem).
size_t petioleBins(const std::vector<double>& w, double max_width) {
  size_t k = 0;
  while (k < w.size() && w[k] < kPetioleWidthShare * max_width) ++k;
  return k < w.size() && double(k) * kWidthBin >= kMinPetiole ? k : 0;
}

}  // namespace

LeafMeasurement measureLeaf(const PointCloud& leaf, const StemLine& stem, double stem_cut, double reference_z) {
  LeafMeasurement out;
  if (leaf.empty()) return out;
  const VoxelGraph g = buildVoxelGraph(leaf, kVoxel, kReach);
  // Where it leaves the stem: the node nearest the stem's centre line.
  uint32_t source = 0;
  auto off_stem = [&](const Eigen::Vector3d& p) { return (p.head<2>() - stem.at(p.z()).head<2>()).norm(); };
  for (uint32_t v = 1; v < g.node.size(); ++v)
    if (off_stem(g.node[v]) < off_stem(g.node[source])) source = v;
  std::vector<double> dist;
  std::vector<uint32_t> parent;
  geodesics(g, {source}, dist, parent);
  uint32_t tip = source;
  for (uint32_t v = 0; v < g.node.size(); ++v)
    if (std::isfinite(dist[v]) && dist[v] > dist[tip]) tip = v;
  const Midrib m = tracePath(g, parent, source, tip);
  const std::vector<double> w = widthsAlong(leaf, m);
  for (double x : w) out.max_width = std::max(out.max_width, x);
  const size_t blade = petioleBins(w, out.max_width);
  for (size_t k = 0; k < w.size(); ++k) (k < blade ? out.narrow_area : out.area) += w[k] * kWidthBin;
  out.narrow_length = std::min(m.s.back(), double(blade) * kWidthBin);
  out.insertion = g.node[source], out.tip = g.node[tip];
  const Eigen::Vector3d first = m.at(std::min(kInclinationRun, m.s.back() / 3)) - out.insertion;
  const double inclination = std::atan2(first.z(), first.head<2>().norm());
  out.inclination_deg = inclination * 180 / M_PI;
  // The part the stem cut took: from the stem's surface to the first node, straight on at the
  // leaf's inclination — its length, its area at the first slice's width, and the insertion
  // that much lower.
  const double gap = std::max(0.0, off_stem(g.node[source]) - stem.radius);
  const double cut_length = gap / std::max(kMinCosine, std::cos(inclination));
  out.base_beyond_cut = off_stem(g.node[source]) > std::max(stem_cut, stem.radius) + kCutSlack;
  out.length = m.s.back() + cut_length;
  out.base_length = cut_length;
  out.base_area = cut_length * w.front();
  out.area += out.narrow_area + out.base_area;
  out.insertion_height = out.insertion.z() - cut_length * std::sin(inclination) - reference_z;
  const Eigen::Vector3d out_dir = m.at(m.s.back() / 2) - stem.at(out.insertion.z());
  double az = std::atan2(out_dir.y(), out_dir.x()) * 180 / M_PI;
  out.azimuth_deg = az < 0 ? az + 360 : az;
  return out;
}

double bladeLength(const LeafMeasurement& leaf) {
  return leaf.narrow_length > 0 ? leaf.length - leaf.base_length - leaf.narrow_length : leaf.length;
}

bool looksPetiolate(const LeafMeasurement& leaf) { return leaf.narrow_length > 0 || leaf.base_beyond_cut; }

void takePetiole(LeafMeasurement& leaf) {
  if (leaf.narrow_length <= 0 && !leaf.base_beyond_cut) return;
  // A narrow start's petiole begins at the stem's surface (the cut part is petiole too).
  const double length = leaf.base_length + leaf.narrow_length, area = leaf.base_area + leaf.narrow_area;
  leaf.length -= length, leaf.area -= area, leaf.petiole_length += length;
  leaf.base_length = leaf.base_area = leaf.narrow_length = leaf.narrow_area = 0;
}

}  // namespace plantrec
