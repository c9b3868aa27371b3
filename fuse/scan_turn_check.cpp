#include "fuse/scan_turn_check.hpp"

#include <algorithm>
#include <cstdio>

#include "capture/median.hpp"
#include "fuse/reconstruction.hpp"
#include "register/turn_constraint.hpp"

namespace plantrec {

std::optional<double> freeTurnScanLine(const std::vector<double>& sharpness, const ScanTurnCheckOptions& o) {
  if (sharpness.size() < o.min_pairs || median(sharpness) >= o.free_scan_median) return std::nullopt;
  return o.free_scan_line;
}

namespace {

std::vector<double> registeredSharpness(const Reconstruction& rec) {
  std::vector<double> s;
  for (const auto* list : {&rec.edges, &rec.rejected})
    for (const auto& e : *list)
      if (e.origin == EdgeOrigin::Registered && e.pairwise.verdict != Verdict::Failed && e.pairwise.turn_sharpness)
        s.push_back(*e.pairwise.turn_sharpness);
  return s;
}

}  // namespace

void checkScanTurns(const ScanTurnCheckOptions& o, Reconstruction& rec) {
  const std::vector<double> sharpness = registeredSharpness(rec);
  const std::optional<double> line = freeTurnScanLine(sharpness, o);
  if (!line) return;
  char why[220];
  std::snprintf(why, sizeof why,
                "the turn about the vertical axis is barely constrained in this scan (its pairs' median sharpness %.2f; a pair "
                "needs %.2f here)",
                median(sharpness), *line);
  const int left = rejectEdges(
      rec,
      [&](size_t e) {
        const ReconstructionEdge& re = rec.edges[e];
        return re.origin == EdgeOrigin::Registered && re.pairwise.turn_sharpness && *re.pairwise.turn_sharpness < *line;
      },
      [&](ReconstructionEdge& re) { markTurnUnconstrained(re.pairwise, why); });
  if (left > 0)
    rec.warnings.push_back(std::to_string(left) + (left == 1 ? " pair" : " pairs") + " left out: " + why +
                           " — the plant's geometry seen this way does not fix the turn (flat leaves seen from above)");
}

}  // namespace plantrec
