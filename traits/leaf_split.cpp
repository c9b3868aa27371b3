#include "traits/leaf_split.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "traits/organ_segmentation.hpp"
#include "traits/voxel_graph.hpp"

namespace plantrec {
namespace {

constexpr int kShared = -1;  // a part below a fork: several leaves' (resolved by geodesic proximity)
constexpr double kBackToStem = 0.5;  // a branch ending this share of the fork's distance from the stem goes back to it

// How far a point is from the stem: from its centre line, plus the height above the traced
// stem's top (a spindle standing on the stem leaves it at its lowest point).
struct OffStem {
  const StemLine& stem;
  double operator()(const Eigen::Vector3d& p) const {
    return (p.head<2>() - stem.at(p.z()).head<2>()).norm() + std::max(0.0, p.z() - stem.top_z);
  }
};

// Where the piece leaves the stem: its node nearest it.
uint32_t stemNode(const VoxelGraph& g, const OffStem& off_stem) {
  uint32_t best = 0;
  for (uint32_t v = 1; v < g.node.size(); ++v)
    if (off_stem(g.node[v]) < off_stem(g.node[best])) best = v;
  return best;
}

int findRoot(std::vector<int>& up, int x) {
  while (up[size_t(x)] != x) x = up[size_t(x)] = up[size_t(up[size_t(x)])];
  return x;
}

// The level sets' connected parts as a tree: each part's parent is the part in the band below
// that most of its nodes' shortest paths come from.
struct LevelSetTree {
  std::vector<int> part;                  // per node; -1: unreachable
  std::vector<int> parent;                // per part; -1: a root
  std::vector<std::vector<int>> children;
  std::vector<double> start, reach;       // per part: its nearest distance, the farthest in its subtree
  std::vector<uint32_t> tip;              // per part: the node at `reach`
  std::vector<Eigen::Vector3d> centre;    // per part: its nodes' mean
  std::vector<size_t> points;             // per part: points in its subtree
};

LevelSetTree levelSetTree(const VoxelGraph& g, const std::vector<double>& dist, const std::vector<uint32_t>& from,
                          const std::vector<size_t>& node_points, double band) {
  const size_t n = g.node.size();
  auto band_of = [&](size_t v) { return int(std::floor(dist[v] / band)); };
  std::vector<int> up(n);
  std::iota(up.begin(), up.end(), 0);
  for (size_t v = 0; v < n; ++v)
    for (const auto& [w, len] : g.edges[v])
      if (std::isfinite(dist[v]) && std::isfinite(dist[w]) && band_of(v) == band_of(w))
        up[size_t(findRoot(up, int(v)))] = findRoot(up, int(w));
  LevelSetTree t;
  t.part.assign(n, -1);
  std::vector<int> id_of_root(n, -1), band_of_part;
  for (size_t v = 0; v < n; ++v) {
    if (!std::isfinite(dist[v])) continue;
    int& id = id_of_root[size_t(findRoot(up, int(v)))];
    if (id < 0) {
      id = int(band_of_part.size());
      band_of_part.push_back(band_of(v)), t.start.push_back(dist[v]), t.reach.push_back(dist[v]), t.tip.push_back(uint32_t(v));
    }
    t.part[v] = id;
    t.start[size_t(id)] = std::min(t.start[size_t(id)], dist[v]);
    if (dist[v] > t.reach[size_t(id)]) t.reach[size_t(id)] = dist[v], t.tip[size_t(id)] = uint32_t(v);
  }
  const size_t parts = band_of_part.size();
  std::vector<std::vector<std::pair<int, int>>> votes(parts);  // (parent part, count)
  for (size_t v = 0; v < n; ++v) {
    const int p = t.part[v], q = t.part[from[v]];
    if (p < 0 || q < 0 || band_of_part[size_t(q)] != band_of_part[size_t(p)] - 1) continue;
    auto& vs = votes[size_t(p)];
    auto it = std::find_if(vs.begin(), vs.end(), [&](const auto& x) { return x.first == q; });
    if (it == vs.end()) vs.emplace_back(q, 1);
    else ++it->second;
  }
  t.parent.assign(parts, -1);
  t.children.resize(parts);
  t.points.assign(parts, 0);
  t.centre.assign(parts, Eigen::Vector3d::Zero());
  std::vector<int> nodes(parts, 0);
  for (size_t v = 0; v < n; ++v)
    if (t.part[v] >= 0) t.points[size_t(t.part[v])] += node_points[v], t.centre[size_t(t.part[v])] += g.node[v], ++nodes[size_t(t.part[v])];
  for (size_t p = 0; p < parts; ++p) t.centre[p] /= nodes[p];
  for (size_t p = 0; p < parts; ++p)
    if (!votes[p].empty())
      t.parent[p] = std::max_element(votes[p].begin(), votes[p].end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
  // Subtree figures, farthest bands first (a child lies one band above its parent).
  std::vector<size_t> order(parts);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return band_of_part[a] > band_of_part[b]; });
  for (size_t p : order) {
    const int q = t.parent[p];
    if (q < 0) continue;
    t.children[size_t(q)].push_back(int(p));
    if (t.reach[p] > t.reach[size_t(q)]) t.reach[size_t(q)] = t.reach[p], t.tip[size_t(q)] = t.tip[p];
    t.points[size_t(q)] += t.points[p];
  }
  for (auto& c : t.children) std::sort(c.begin(), c.end());
  return t;
}

// The branches at part p that go on for a leaf's length — none where one of them goes back to the
// stem (ends nearer it than half the fork's distance): that is another leaf's base, two leaves
// crossing (an X, whose four arms are two leaves, not four), which stay one piece.
std::vector<int> leafBranches(const VoxelGraph& g, const LevelSetTree& t, size_t p, const OffStem& off_stem,
                              double min_length, size_t min_points) {
  std::vector<int> branches;
  for (int c : t.children[p]) {
    if (t.reach[size_t(c)] - t.start[size_t(c)] < min_length || t.points[size_t(c)] < min_points) continue;
    if (off_stem(g.node[t.tip[size_t(c)]]) < kBackToStem * off_stem(t.centre[p])) return {};
    branches.push_back(c);
  }
  return branches;
}

// Leaf labels per part, from the roots down: where two or more children go on for a leaf's
// length, each starts a leaf and the chain above the fork becomes shared.
std::vector<int> labelParts(const VoxelGraph& g, const LevelSetTree& t, const OffStem& off_stem, double min_length,
                            size_t min_points) {
  const size_t parts = t.parent.size();
  std::vector<int> label(parts, kShared);
  std::vector<bool> forked;
  std::vector<std::pair<int, int>> stack;  // (part, leaf)
  for (size_t p = 0; p < parts; ++p)
    if (t.parent[p] < 0) stack.emplace_back(int(p), int(forked.size())), forked.push_back(false);
  while (!stack.empty()) {
    const auto [p, leaf] = stack.back();
    stack.pop_back();
    label[size_t(p)] = leaf;
    const std::vector<int> branches = leafBranches(g, t, size_t(p), off_stem, min_length, min_points);
    const bool fork = branches.size() >= 2;
    if (fork) forked[size_t(leaf)] = true;
    for (int c : t.children[size_t(p)]) {
      if (fork && std::find(branches.begin(), branches.end(), c) != branches.end())
        stack.emplace_back(c, int(forked.size())), forked.push_back(false);
      else
        stack.emplace_back(c, leaf);
    }
  }
  for (int& l : label)
    if (l >= 0 && forked[size_t(l)]) l = kShared;
  return label;
}

// Shared and unreachable nodes to the leaf nearest along the surface (else in space).
std::vector<int> nodeLeaves(const VoxelGraph& g, const LevelSetTree& t, const std::vector<int>& part_label) {
  const size_t n = g.node.size();
  std::vector<int> leaf(n, kShared);
  std::vector<uint32_t> sources;
  for (size_t v = 0; v < n; ++v)
    if (t.part[v] >= 0 && part_label[size_t(t.part[v])] >= 0) leaf[v] = part_label[size_t(t.part[v])], sources.push_back(uint32_t(v));
  if (sources.empty()) return std::vector<int>(n, 0);
  std::vector<double> dist;
  std::vector<uint32_t> from;
  geodesics(g, sources, dist, from);
  for (size_t v = 0; v < n; ++v) {
    if (leaf[v] >= 0) continue;
    uint32_t s = uint32_t(v);
    if (std::isfinite(dist[v])) {
      while (leaf[s] < 0 && from[s] != s) s = from[s];
    } else {
      s = sources[0];
      for (uint32_t c : sources)
        if ((g.node[c] - g.node[v]).squaredNorm() < (g.node[s] - g.node[v]).squaredNorm()) s = c;
    }
    leaf[v] = leaf[s];
  }
  return leaf;
}

}  // namespace

std::vector<std::vector<size_t>> splitIntoLeaves(const PointCloud& piece, const StemLine& stem, double min_length,
                                                 size_t min_points, const LeafSplitOptions& o) {
  if (piece.empty()) return {};
  const VoxelGraph g = buildVoxelGraph(piece, o.voxel, o.reach);
  std::vector<size_t> node_points(g.node.size(), 0);
  for (uint32_t v : g.point_node) ++node_points[v];
  std::vector<double> dist;
  std::vector<uint32_t> from;
  const OffStem off_stem{stem};
  geodesics(g, {stemNode(g, off_stem)}, dist, from);
  const LevelSetTree t = levelSetTree(g, dist, from, node_points, o.band);
  const std::vector<int> leaf = nodeLeaves(g, t, labelParts(g, t, off_stem, min_length, min_points));
  // Leaves numbered in the order of their first point.
  std::vector<int> number(*std::max_element(leaf.begin(), leaf.end()) + 1, -1);
  std::vector<std::vector<size_t>> out;
  for (size_t i = 0; i < piece.size(); ++i) {
    int& k = number[size_t(leaf[g.point_node[i]])];
    if (k < 0) k = int(out.size()), out.emplace_back();
    out[size_t(k)].push_back(i);
  }
  return out;
}

}  // namespace plantrec
