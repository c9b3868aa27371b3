#include "fuse/loop_closures.hpp"

#include <algorithm>

#include "fuse/multiview_refinement.hpp"

namespace plantrec {
namespace {

constexpr double kAcrossChains = 360;  // a sort key after every angle, before the frame distance

// Candidates of view i: within the angle, and the wide ones (sort keys: the angle, or
// kAcrossChains plus the frame distance).
void candidatesOf(size_t i, const OdometryChains& od, const std::vector<bool>& sweepable, const LoopClosureOptions& o,
                  std::vector<std::pair<double, size_t>>& near, std::vector<std::pair<double, size_t>>& wide) {
  for (size_t j = 0; j + 1 < i; ++j) {
    const bool wide_ok = i < sweepable.size() && sweepable[i] && sweepable[j] && od.T_world_cam.size() <= o.wide_max_views;
    if (od.chain[j] != od.chain[i]) {
      if (wide_ok) wide.emplace_back(kAcrossChains + double(i - j), j);
      continue;
    }
    const double a = opticalAxisAngleDeg(od.T_world_cam[i], od.T_world_cam[j]);
    if (a < o.max_angle_deg)
      near.emplace_back(a, j);
    else if (a <= o.wide_max_angle_deg && wide_ok)
      wide.emplace_back(a, j);
  }
}

}  // namespace

std::vector<LoopCandidate> loopClosureCandidates(const OdometryChains& od, const std::vector<bool>& sweepable,
                                                 const LoopClosureOptions& o) {
  const size_t n = od.T_world_cam.size();
  std::vector<std::pair<size_t, size_t>> pairs;
  std::vector<int> taking_part(n, 0);  // pairs a view is in, either side (odometry aside)
  auto take = [&](size_t i, size_t j) { pairs.emplace_back(i, j), ++taking_part[i], ++taking_part[j]; };
  std::vector<std::vector<std::pair<double, size_t>>> wide(n);
  for (size_t i = 0; i < n; ++i) {
    std::vector<std::pair<double, size_t>> near;
    candidatesOf(i, od, sweepable, o, near, wide[i]);
    std::sort(near.begin(), near.end());
    std::sort(wide[i].begin(), wide[i].end());
    for (size_t k = 0; k < near.size() && int(k) < o.per_view; ++k) take(i, near[k].second);
  }
  // Views in too few pairs (counted both ways: the views of a second ring pair with the first's).
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < wide[i].size() && taking_part[i] < o.min_per_view; ++k) take(i, wide[i][k].second);
  std::vector<LoopCandidate> out;
  for (const auto& [i, j] : pairs) {
    LoopCandidate c{i, j, std::nullopt};
    if (od.chain[i] == od.chain[j]) c.guess = od.T_world_cam[j].inverse() * od.T_world_cam[i];
    out.push_back(c);
  }
  return out;
}

std::vector<Eigen::Isometry3d> joinChains(OdometryChains od, const std::vector<PoseGraphEdge>& edges,
                                          const std::vector<bool>& usable) {
  auto& T = od.T_world_cam;
  for (size_t e = 0; e < edges.size(); ++e) {
    const size_t s = size_t(edges[e].source), t = size_t(edges[e].target);
    if (!usable[e] || od.chain[s] == od.chain[t]) continue;
    const bool move_source = od.chain[s] > od.chain[t];
    const size_t moved = std::max(od.chain[s], od.chain[t]), kept = std::min(od.chain[s], od.chain[t]);
    // T_world_s = T_world_t · T_ts: the source's chain moves by M = T_world_t · T_ts · T_world_s⁻¹
    // (or the target's by its inverse relation).
    const Eigen::Isometry3d M = move_source ? Eigen::Isometry3d(T[t] * edges[e].T_target_source * T[s].inverse())
                                            : Eigen::Isometry3d(T[s] * edges[e].T_target_source.inverse() * T[t].inverse());
    for (size_t k = 0; k < T.size(); ++k)
      if (od.chain[k] == moved) T[k] = M * T[k], od.chain[k] = kept;
  }
  return T;
}

}  // namespace plantrec
