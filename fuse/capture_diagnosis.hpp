// What a reconstruction tells about its capture: which views were left out of the model and
// why, how far apart neighbouring views were and how much they overlapped, how much of the
// surface only one view saw — and, from those figures, what to do differently.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace plantrec {

struct Reconstruction;

struct DroppedView {
  int view = 0;
  int group = 0;       // its index in Reconstruction::components (0 is the model)
  std::string reason;  // for people; the same for every view of a group
};

struct CaptureDiagnosis {
  std::vector<DroppedView> dropped;
  // Between neighbouring views in frame order: the rotation of their registration — of those
  // that registered (usable verdicts); where none did, the best guesses of the others, if they
  // outnumber the pairs whose turn about the vertical was free (those tell no angle). Medians;
  // empty where no pair tells the angle.
  std::optional<double> neighbour_angle_deg, neighbour_overlap;
  std::vector<std::string> advice;
};

// Thresholds of the advice (README "Scanning a plant" gives the figures behind them).
struct CaptureAdviceOptions {
  // Neighbouring views farther apart than this overlap too little on a small plant: the
  // benchmark's 4-view (90°) scans of potted plants fail where 12-view (30°) ones register.
  double max_neighbour_angle_deg = 45;
  // A model whose surface was seen this often by one view only misses much of it in the mesh
  // (--mesh-min-views 2 drops what one view saw).
  double max_seen_once_share = 0.3;
};

// "[2, 3]"
std::string viewList(const std::vector<int>& views);

CaptureDiagnosis diagnoseCapture(const Reconstruction& rec, int mesh_min_views, const CaptureAdviceOptions& options = {});

}  // namespace plantrec
