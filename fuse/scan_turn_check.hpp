// After all pairs are registered, the scan's turn figures taken together. A pair's turn
// sharpness (register/turn_constraint.hpp) is judged against a line that suits scans whose
// geometry fixes the turn about the plant's vertical: there most right pairs measure 0.35 and more,
// and the few near the line are right too. A scan whose pairs mostly measure near or below the
// line — a small broadleaf looked down on, its flat leaves turning onto themselves — shows that its
// geometry does not fix the turn: its pairs just above the line are the upper tail of the same
// free turn, not fixed ones, and are left out as the others are.
#pragma once

#include <optional>
#include <vector>

namespace plantrec {

struct Reconstruction;

struct ScanTurnCheckOptions {
  // A scan whose pairs' median sharpness is below this leaves the turn free, and a pair of it
  // needs `free_scan_line`. Measured (daylight, 13 twelve-view scans of pepper, sugarcane and
  // maize, the axis probed at the plant; 312 registered 30° and 60° pairs): of 33 pairs called
  // ok at 0.20–0.30, 23 were 0.4–1.8° / 5–27 mm off, all of peppers looked down on from 1.3 m
  // (those scans' medians 0.19 and 0.20), and one pair at 0.30–0.35. Right sugarcane pairs at
  // 0.21–0.28 lie in an indoor two-ring scan whose median is 0.52 (it keeps the pair line).
  double free_scan_median = 0.3;
  double free_scan_line = 0.3;
  size_t min_pairs = 4;  // fewer pairs say nothing about the scan
};

// The sharpness a pair of a scan with these pairs' sharpness figures needs beyond the pair
// line; none where the scan's geometry fixes the turn (or it has too few pairs).
std::optional<double> freeTurnScanLine(const std::vector<double>& sharpness, const ScanTurnCheckOptions& options = {});

// Leaves out of the pose graph (to the rejected pairs, uncertain: TurnUnconstrained) the edges
// whose sharpness is below that line, with a warning.
void checkScanTurns(const ScanTurnCheckOptions& options, Reconstruction& rec);

}  // namespace plantrec
