#include "eval/trait_error.hpp"

#include <algorithm>
#include <cmath>

namespace plantrec {
namespace {

constexpr double kStalkBelowSoil = 0.02;  // m: where the generated stalk's axis starts (sim/plant_generator.cpp)
constexpr double kHeightStep = 0.005, kMaxHeightOffset = 0.03;  // m: the insertion offset searched
constexpr double kAzimuthStep = 5, kAzimuthScale = 30;           // degrees

double angleGap(double a, double b) { return std::abs(std::remainder(a - b, 360.0)); }

// Greedy pairs under one offset (height δ, turn θ): cost |Δh − δ| / max_gap + |Δaz − θ| / 30°,
// pairs under a cost of 1 only.
std::vector<LeafMatch> greedyPairs(const std::vector<LeafMeasurement>& m, const std::vector<LeafTraits>& t, double max_gap,
                                   double dh, double dt, double* total) {
  struct Candidate {
    double cost;
    int a, b;
  };
  std::vector<Candidate> c;
  for (int a = 0; a < int(m.size()); ++a)
    for (int b = 0; b < int(t.size()); ++b) {
      const double cost = std::abs(m[size_t(a)].insertion_height - t[size_t(b)].insertion_height - dh) / max_gap +
                          angleGap(m[size_t(a)].azimuth_deg - dt, t[size_t(b)].azimuth_deg) / kAzimuthScale;
      if (cost < 1) c.push_back({cost, a, b});
    }
  std::sort(c.begin(), c.end(), [](const Candidate& x, const Candidate& y) {
    return x.cost != y.cost ? x.cost < y.cost : (x.a != y.a ? x.a < y.a : x.b < y.b);
  });
  std::vector<bool> used_a(m.size(), false), used_b(t.size(), false);
  std::vector<LeafMatch> out;
  *total = 0;
  for (const auto& k : c) {
    if (used_a[size_t(k.a)] || used_b[size_t(k.b)]) continue;
    used_a[size_t(k.a)] = used_b[size_t(k.b)] = true;
    LeafMatch l;
    l.measured = k.a, l.truth = k.b;
    out.push_back(l);
    *total += k.cost;
  }
  return out;
}

}  // namespace

std::vector<LeafMatch> matchLeaves(const std::vector<LeafMeasurement>& m, const std::vector<LeafTraits>& t, double max_gap) {
  std::vector<LeafMatch> best;
  double best_cost = 0;
  for (double dh = -kMaxHeightOffset; dh <= kMaxHeightOffset + 1e-9; dh += kHeightStep)
    for (double dt = 0; dt < 360; dt += kAzimuthStep) {
      double cost = 0;
      std::vector<LeafMatch> p = greedyPairs(m, t, max_gap, dh, dt, &cost);
      if (p.size() > best.size() || (p.size() == best.size() && cost < best_cost)) best = std::move(p), best_cost = cost;
    }
  return best;
}

std::optional<double> trueStemDiameterAt(const PlantTraits& t, double height) {
  if (t.stalk_diameter.empty()) return std::nullopt;
  double s = -kStalkBelowSoil;
  for (size_t k = 0; k < t.stalk_diameter.size() && k < t.internode_length.size(); ++k) {
    s += t.internode_length[k];
    if (s >= height) return t.stalk_diameter[k];
  }
  return t.stalk_diameter.back();
}

TraitError compareTraits(const PlantMeasurement& m, const PlantTraits& t, double stem_height, double max_gap) {
  TraitError e;
  e.height_error = m.height_m - t.height;
  if (const auto d = trueStemDiameterAt(t, stem_height); d && m.stem_diameter_m) e.stem_diameter_error = *m.stem_diameter_m - *d;
  if (t.projected_area > 0) e.projected_area_error = m.projected_area_m2 - t.projected_area;
  e.leaf_count = int(m.leaves.size());
  e.true_leaf_count = int(t.leaves.size());
  e.leaf_area_error = m.leaf_area_m2 - t.totalLeafArea();
  e.leaves = matchLeaves(m.leaves, t.leaves, max_gap);
  for (auto& l : e.leaves) {
    const LeafMeasurement& a = m.leaves[size_t(l.measured)];
    const LeafTraits& r = t.leaves[size_t(l.truth)];
    l.length_error = a.length - r.length, l.area_error = a.area - r.area, l.width_error = a.max_width - r.width;
    l.insertion_error = a.insertion_height - r.insertion_height;
  }
  return e;
}

}  // namespace plantrec
