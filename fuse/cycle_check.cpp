#include "fuse/cycle_check.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "capture/median.hpp"

namespace plantrec {
namespace {

using EdgeIndex = std::map<std::pair<int, int>, std::vector<size_t>>;  // (lower view, higher view) -> usable edges

EdgeIndex indexEdges(const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& usable) {
  EdgeIndex index;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (!usable[e] || edges[e].source == edges[e].target) continue;
    const auto key = std::minmax(edges[e].source, edges[e].target);
    index[{key.first, key.second}].push_back(e);
  }
  return index;
}

// T_to_from of an edge, taken in either direction.
Eigen::Isometry3d relative(const PoseGraphEdge& e, int to, int from) {
  if (e.target == to && e.source == from) return e.T_target_source;
  return e.T_target_source.inverse();
}

CycleTriangle closeTriangle(const std::vector<PoseGraphEdge>& edges, int a, int b, int c, size_t ab, size_t bc, size_t ca) {
  CycleTriangle t{a, b, c, {ab, bc, ca}, 0, 0, false};
  const Eigen::Isometry3d loop = relative(edges[ca], a, c) * relative(edges[bc], c, b) * relative(edges[ab], b, a);
  t.rotation_deg = Eigen::AngleAxisd(loop.linear()).angle() * 180 / M_PI;
  t.translation_m = loop.translation().norm();
  return t;
}

std::vector<CycleTriangle> findTriangles(const std::vector<PoseGraphEdge>& edges, const EdgeIndex& index) {
  std::map<int, std::vector<int>> higher;  // view -> its neighbours above it
  for (const auto& entry : index) higher[entry.first.first].push_back(entry.first.second);
  std::vector<CycleTriangle> out;
  for (const auto& [a, ns] : higher)
    for (size_t x = 0; x < ns.size(); ++x)
      for (size_t y = x + 1; y < ns.size(); ++y) {
        const int b = std::min(ns[x], ns[y]), c = std::max(ns[x], ns[y]);
        const auto bc = index.find({b, c});
        if (bc == index.end()) continue;
        for (size_t ab : index.at({a, b}))
          for (size_t cb : bc->second)
            for (size_t ca : index.at({a, c})) out.push_back(closeTriangle(edges, a, b, c, ab, cb, ca));
      }
  return out;
}

// The tolerances (the scan's own noise, or the fixed ones), and each triangle's verdict.
void judgeTriangles(const CycleCheckOptions& o, CycleCheckResult& r) {
  r.max_rotation_deg = o.fixed_rotation_deg, r.max_translation_m = o.fixed_translation_m;
  if (r.triangles.size() >= o.min_triangles_for_median) {
    std::vector<double> rot, tr;
    for (const auto& t : r.triangles) rot.push_back(t.rotation_deg), tr.push_back(t.translation_m);
    r.max_rotation_deg = std::max(o.min_rotation_deg, o.median_factor * upperMedian(rot));
    r.max_translation_m = std::max(o.min_translation_m, o.median_factor * upperMedian(tr));
  }
  for (auto& t : r.triangles) t.failed = t.rotation_deg > r.max_rotation_deg || t.translation_m > r.max_translation_m;
}

bool inPlay(const CycleTriangle& t, const std::vector<bool>& out_of_play) {
  return !out_of_play[t.edges[0]] && !out_of_play[t.edges[1]] && !out_of_play[t.edges[2]];
}

void countCycles(const std::vector<CycleTriangle>& triangles, const std::vector<bool>& out_of_play, CycleCheckResult& r) {
  std::fill(r.cycles.begin(), r.cycles.end(), 0);
  std::fill(r.failed.begin(), r.failed.end(), 0);
  for (const auto& t : triangles) {
    if (!inPlay(t, out_of_play)) continue;
    for (size_t e : t.edges) ++r.cycles[e], r.failed[e] += t.failed;
  }
}

bool allFail(const CycleCheckResult& r, size_t e) { return r.cycles[e] > 0 && r.failed[e] == r.cycles[e]; }

// The edge the failing triangles point at: every triangle through it fails, at least
// kMinFailedTriangles of them (one failing triangle cannot say which of its edges is wrong),
// and no partner in them fails every triangle of its own as often. Of several, the one failing
// most triangles (then the lowest index). Returns edges.size() when there is none.
constexpr int kMinFailedTriangles = 2;
size_t blamedEdge(const std::vector<CycleTriangle>& triangles, const std::vector<bool>& out_of_play, const CycleCheckResult& r) {
  size_t best = r.cycles.size();
  for (size_t e = 0; e < r.cycles.size(); ++e) {
    if (out_of_play[e] || !allFail(r, e) || r.failed[e] < kMinFailedTriangles) continue;
    bool alone = true;
    for (const auto& t : triangles) {
      if (!inPlay(t, out_of_play) || std::find(std::begin(t.edges), std::end(t.edges), e) == std::end(t.edges)) continue;
      for (size_t p : t.edges)
        if (p != e && allFail(r, p) && r.failed[p] >= r.failed[e]) alone = false;
    }
    if (alone && (best == r.cycles.size() || r.failed[e] > r.failed[best])) best = e;
  }
  return best;
}

}  // namespace

CycleCheckResult checkCycles(const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& usable,
                             const CycleCheckOptions& o) {
  CycleCheckResult r;
  r.inconsistent.assign(edges.size(), false);
  r.cycles.assign(edges.size(), 0);
  r.failed.assign(edges.size(), 0);
  r.triangles = findTriangles(edges, indexEdges(edges, usable));
  judgeTriangles(o, r);
  std::vector<bool> out_of_play(edges.size(), false);
  for (size_t e = 0; e < edges.size(); ++e) out_of_play[e] = !usable[e];
  // One edge at a time: with it gone, its triangles no longer count against its partners.
  for (;;) {
    countCycles(r.triangles, out_of_play, r);
    const size_t e = blamedEdge(r.triangles, out_of_play, r);
    if (e == edges.size()) break;
    r.inconsistent[e] = out_of_play[e] = true;
  }
  countCycles(r.triangles, std::vector<bool>(edges.size(), false), r);  // the counts as measured, for the report
  return r;
}

}  // namespace plantrec
