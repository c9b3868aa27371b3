#include "fuse/capture_diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "capture/median.hpp"
#include "fuse/reconstruction.hpp"
#include "register/alignment_quality.hpp"

namespace plantrec {

std::string viewList(const std::vector<int>& views) {
  std::string s = "[";
  for (size_t i = 0; i < views.size(); ++i) s += (i ? ", " : "") + std::to_string(views[i]);
  return s + "]";
}

namespace {

std::string pairText(const ReconstructionEdge& e) {
  return std::to_string(e.edge.source) + " -> " + std::to_string(e.edge.target) + " " + verdictName(e.pairwise.verdict) +
         (e.pairwise.reason.empty() ? "" : " (" + e.pairwise.reason + ")");
}

// Why a registered pair did not place its views: the cycle check or the pose graph.
const char* graphRefusal(const ReconstructionEdge& e) {
  if (e.cycle_inconsistent) return "failed every triangle of views through it (cycle check)";
  return "contradicted the other pairs (pose graph)";
}

// Why the views of group g (not the model's) were left out: the pairs tried between them and
// the model, rejected by their verdict, the cycle check or the pose graph.
std::string whyLeftOut(const Reconstruction& rec, int g) {
  std::vector<bool> in_group(rec.registered.size(), false);
  for (int v : rec.components[size_t(g)]) in_group[size_t(v)] = true;
  auto across = [&](const ReconstructionEdge& e) {
    const bool a = in_group[size_t(e.edge.source)], b = in_group[size_t(e.edge.target)];
    return (a && rec.registered[size_t(e.edge.target)]) || (b && rec.registered[size_t(e.edge.source)]);
  };
  std::string why = "no kept pair with the model's views";
  std::vector<std::string> tried;  // the pairs that were in the graph first: they nearly placed the group
  for (const auto& e : rec.edges)
    if (across(e) && !e.kept)
      tried.push_back(std::to_string(e.edge.source) + " -> " + std::to_string(e.edge.target) + " " + graphRefusal(e));
  // A pair left out for want of a loop (fuse/uncorroborated_edges.hpp) may join two views of the
  // group: it is the pair that would have placed it.
  auto uncorroborated = [&](const ReconstructionEdge& e) {
    return (in_group[size_t(e.edge.source)] || in_group[size_t(e.edge.target)]) && e.pairwise.hasDoubt(VerdictReason::Uncorroborated);
  };
  for (const auto& e : rec.rejected)
    if (uncorroborated(e)) tried.push_back(pairText(e));
  for (const auto& e : rec.rejected)
    if (across(e) && !uncorroborated(e)) tried.push_back(pairText(e));
  if (tried.empty()) return why + "; none was tried (no view of the model looked the same way)";
  why += ": ";
  for (size_t i = 0; i < tried.size() && i < 2; ++i) why += (i ? "; " : "") + tried[i];
  if (tried.size() > 2) why += "; " + std::to_string(tried.size() - 2) + " more";
  return why;
}

// The registration between view i and i - 1, kept or rejected (odometry), if it was tried.
const ReconstructionEdge* neighbourPair(const Reconstruction& rec, int i) {
  for (const auto* list : {&rec.edges, &rec.rejected})
    for (const auto& e : *list)
      if (!e.edge.loop_closure && e.origin == EdgeOrigin::Registered && e.edge.source == i && e.edge.target == i - 1) return &e;
  return nullptr;
}

// A view the pose graph placed where the views overlapping it saw through it.
std::string disagreementText(const ViewDisagreement& x) {
  char buf[300];
  std::snprintf(buf, sizeof buf,
                "placed by the pose graph where %s overlapping it saw through it (%.0f %% of the points; a pair that "
                "fit but was wrong placed it)",
                x.neighbours == 1 ? "the one view" : (std::string("the ") + std::to_string(x.neighbours) + " views").c_str(),
                100 * x.free_space);
  return buf;
}

// The angle between neighbouring views, from their pairs. A pair whose turn about the vertical
// was free (a round pot) says nothing of it: its estimate may be any turn (a bare-floor pepper's
// came out 180°). Those that registered (usable verdicts) tell it; where none did, the best
// guesses of the others whose turn was not free — but only where they are more than the free
// ones. One failed pair among free ones is no angle of the capture: a daylight-greenhouse pepper
// 30° apart, 10 of 11 pairs free, the one failed at 131° made it "about 147° apart: too far"
// instead of the round pot's advice.
struct NeighbourAngles {
  struct Figures {
    std::vector<double> angles, overlaps;
  };
  Figures usable, guessed;
  int pairs = 0, turn_free = 0;

  void add(const ReconstructionEdge& e) {
    ++pairs;
    if (e.pairwise.hasDoubt(VerdictReason::TurnUnconstrained)) {
      ++turn_free;
      return;
    }
    Figures& f = usableVerdict(e.pairwise) ? usable : guessed;
    f.angles.push_back(Eigen::AngleAxisd(e.edge.T_target_source.rotation()).angle() * 180 / M_PI);
    f.overlaps.push_back(e.pairwise.overlap);
  }
  // The figures the angle is taken from; null when no pair tells it.
  const Figures* telling() const {
    if (!usable.angles.empty()) return &usable;
    if (int(guessed.angles.size()) > turn_free) return &guessed;
    return nullptr;
  }
};

}  // namespace

CaptureDiagnosis diagnoseCapture(const Reconstruction& rec, int mesh_min_views, const CaptureAdviceOptions& o) {
  CaptureDiagnosis d;
  for (size_t g = 1; g < rec.components.size(); ++g) {
    const std::string why = whyLeftOut(rec, int(g));
    for (int v : rec.components[g]) {
      const auto it = std::find_if(rec.disagreeing.begin(), rec.disagreeing.end(), [&](const ViewDisagreement& x) { return x.view == v; });
      d.dropped.push_back({v, int(g), it == rec.disagreeing.end() ? why : disagreementText(*it)});
    }
  }
  NeighbourAngles a;
  for (int i = 1; i < int(rec.registered.size()); ++i)
    if (const ReconstructionEdge* e = neighbourPair(rec, i)) a.add(*e);
  if (const NeighbourAngles::Figures* f = a.telling()) d.neighbour_angle_deg = median(f->angles), d.neighbour_overlap = median(f->overlaps);
  const double seen_once = rec.coverage.seenOnceShare();

  char buf[400];
  if (!d.dropped.empty() && d.neighbour_angle_deg && *d.neighbour_angle_deg > o.max_neighbour_angle_deg) {
    std::snprintf(buf, sizeof buf,
                  "neighbouring views are about %.0f deg apart: too far to register reliably; take at least "
                  "%d views per ring, at most %.0f deg apart (README: Scanning a plant)",
                  *d.neighbour_angle_deg,
                  int(std::ceil(360.0 / o.max_neighbour_angle_deg)), o.max_neighbour_angle_deg);
    d.advice.push_back(buf);
  } else if (!d.dropped.empty() && 2 * a.turn_free >= a.pairs && a.turn_free > 0) {
    std::snprintf(buf, sizeof buf,
                  "%d of %d neighbouring pairs fit as well turned about the plant's vertical as not (a round pot, smooth "
                  "leaves): put something that is not round on the floor beside the pot (a box, a labelled stick) so that "
                  "the turn shows, or scan on a turntable (README: Scanning a plant)",
                  a.turn_free, a.pairs);
    d.advice.push_back(buf);
  } else if (!d.dropped.empty()) {
    d.advice.push_back("views failed although their neighbours are close: did the plant move, or is it far (> 1.5 m) or in "
                       "daylight noise? Re-take those views, or add views between them (README: Scanning a plant)");
  }
  if (mesh_min_views > 1 && seen_once > o.max_seen_once_share) {
    std::snprintf(buf, sizeof buf,
                  "%.0f %% of the surface was seen by one view only, which the mesh leaves out (--mesh-min-views %d): take more "
                  "views, or accept a noisier mesh with --mesh-min-views 1",
                  100 * seen_once, mesh_min_views);
    d.advice.push_back(buf);
  }
  return d;
}

}  // namespace plantrec
