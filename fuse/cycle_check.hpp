// Before the pose graph: the relative poses around every triangle of views (a, b, c with an
// edge between each two) must compose to the identity within the registration noise. A pair
// that fits well but is wrong — a pot slid round its axis by a centimetre or two, a plant turned
// by a degree — passes every pairwise figure, and the pose graph's pruning (3° / 3 cm) lets a
// slide that small through; its triangles do not. An edge is blamed only where the evidence
// points at it alone: every triangle through it fails, two at least, and no partner in them
// fails all of its own as often. An edge in one triangle only, or two wrong edges sharing
// their triangles, are not blamed (the pose graph and the view check still judge them).
// Two edges between the same views (a given one beside a registered one) are judged apart.
#pragma once

#include <vector>

#include "fuse/pose_graph.hpp"

namespace plantrec {

struct CycleCheckOptions {
  // A triangle fails when its composition is off by more than `median_factor` times the median
  // over the scan's triangles (the scan's own noise: most triangles are right), and by more
  // than the floor. Measured on the reconstructions of simulated 2x12 orbits
  // (45 and 42–44 triangles): the largest right triangle is 3.8–5.7 times the median (clean:
  // median 0.04° / 0.7 mm, largest 0.19° / 3.7 mm; greenhouse daylight: median 0.14–0.22° /
  // 2.4–3.9 mm, largest 0.99° / 19 mm) — so a slide like the real-capture issue's (0.67° /
  // 17.7 mm on a clean scan) fails its triangles on clean scans and hides in daylight noise.
  double median_factor = 8;
  double min_rotation_deg = 0.25, min_translation_m = 0.004;
  // With fewer triangles the median says little: fixed tolerances instead.
  size_t min_triangles_for_median = 5;
  double fixed_rotation_deg = 1.0, fixed_translation_m = 0.01;
};

struct CycleTriangle {
  int a = 0, b = 0, c = 0;          // views, a < b < c
  size_t edges[3] = {0, 0, 0};      // indices into the edge list: a–b, b–c, c–a
  double rotation_deg = 0, translation_m = 0;  // of T_ac · T_cb · T_ba, which should be the identity
  bool failed = false;
};

struct CycleCheckResult {
  std::vector<CycleTriangle> triangles;  // every triangle of `edges` (each combination where a pair has several)
  double max_rotation_deg = 0, max_translation_m = 0;  // the tolerances applied
  std::vector<bool> inconsistent;        // per edge: blamed, to be left out of the pose graph
  std::vector<int> cycles, failed;       // per edge: triangles through it, and how many of them failed
};

// What a reconstruction reports of it.
struct CycleCheckSummary {
  int triangles = 0, failed = 0;
  double max_rotation_deg = 0, max_translation_m = 0;  // the tolerances applied
};

// `usable` marks the edges that take part (the others are ignored, e.g. rejected pairs).
CycleCheckResult checkCycles(const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& usable,
                             const CycleCheckOptions& options = {});

}  // namespace plantrec
