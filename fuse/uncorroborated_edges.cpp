#include "fuse/uncorroborated_edges.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "fuse/reconstruction.hpp"

namespace plantrec {
namespace {

// Union-find over the views (path halving).
struct ViewSets {
  std::vector<int> parent;
  explicit ViewSets(int n) : parent(size_t(n)) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int v) {
    while (parent[size_t(v)] != v) v = parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
    return v;
  }
  void join(int a, int b) { parent[size_t(find(a))] = find(b); }
};

std::pair<int, int> viewPair(const std::pair<int, int>& e) { return std::minmax(e.first, e.second); }

}  // namespace

std::vector<bool> bridgeEdges(const std::vector<std::pair<int, int>>& edges) {
  int n = 0;
  for (const auto& [a, b] : edges) n = std::max({n, a + 1, b + 1});
  // A few hundred edges at most (72 views): each edge's views joined without it, O(E²).
  std::vector<bool> bridge(edges.size(), false);
  for (size_t e = 0; e < edges.size(); ++e) {
    if (edges[e].first == edges[e].second) continue;
    ViewSets sets(n);
    for (size_t f = 0; f < edges.size(); ++f)
      if (viewPair(edges[f]) != viewPair(edges[e])) sets.join(edges[f].first, edges[f].second);
    bridge[e] = sets.find(edges[e].first) != sets.find(edges[e].second);
  }
  return bridge;
}

int leaveOutUncorroboratedEdges(Reconstruction& rec) {
  std::vector<std::pair<int, int>> graph;
  std::vector<size_t> index;  // into rec.edges
  for (size_t e = 0; e < rec.edges.size(); ++e)
    if (!rec.edges[e].cycle_inconsistent) graph.emplace_back(rec.edges[e].edge.source, rec.edges[e].edge.target), index.push_back(e);
  const std::vector<bool> bridge = bridgeEdges(graph);
  std::vector<bool> leave(rec.edges.size(), false);
  for (size_t k = 0; k < index.size(); ++k) {
    const ReconstructionEdge& e = rec.edges[index[k]];
    leave[index[k]] = bridge[k] && e.origin == EdgeOrigin::Registered && e.pairwise.verdict == Verdict::Uncertain;
  }
  std::string names;
  const int left = rejectEdges(
      rec, [&](size_t e) { return bool(leave[e]); },
      [&](ReconstructionEdge& re) {
        re.pairwise.doubts.push_back(VerdictReason::Uncorroborated);
        re.pairwise.reason += "; no loop of views confirms it";
        names += (names.empty() ? "" : ", ") + std::to_string(re.edge.source) + " -> " + std::to_string(re.edge.target);
      });
  if (left > 0)
    rec.warnings.push_back((left == 1 ? "pair " + names + " uncertain, and no loop of views runs through it to confirm it: it places"
                                      : "pairs " + names + " uncertain, and no loop of views runs through them to confirm them: they place") +
                           std::string(" no view (take more views, closer together, so that pairs overlap in loops; README: Scanning a plant)"));
  return left;
}

}  // namespace plantrec
