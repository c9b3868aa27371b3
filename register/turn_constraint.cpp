#include "register/turn_constraint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "register/voxel_hash_map.hpp"
#include "capture/median.hpp"

namespace plantrec {
namespace {

// Where the plant's axis is, is not known: seen from one side, a pot's points lie in front of
// it by up to its radius. The axis is searched on a horizontal grid around the points' median,
// and the freest one counts (is there a vertical about which the alignment turns freely?).
constexpr double kAxisSearchHalfWidth = 0.12;  // m: a pot of 15 cm radius seen from one side
constexpr double kAxisSearchStep = 0.06;       // m
// The source thinned to this many points for the check: the share of inliers a turn loses is
// then known to about ±2 %, far finer than the gap between free (< 0.12) and fixed (> 0.32) turns.
constexpr size_t kMaxCheckedPoints = 1000;

// The candidate axes: verticals on a grid about the plant's axis where it is known, else about
// the target points' horizontal median (with the surroundings in the cloud, the median may lie
// far from the plant: the pot's axis then is off the grid, and every turn looks fixed).
std::vector<Eigen::Vector3d> candidateAxisPoints(const PointCloud& target, const Eigen::Vector3d& up,
                                                 const std::optional<Eigen::Vector3d>& plant_axis_point) {
  const Eigen::Vector3d a = up.unitOrthogonal(), b = up.cross(a);
  Eigen::Vector3d centre;
  if (plant_axis_point) {
    centre = a.dot(*plant_axis_point) * a + b.dot(*plant_axis_point) * b;
  } else {
    std::vector<double> u, v;
    u.reserve(target.size()), v.reserve(target.size());
    for (const auto& p : target.points) u.push_back(a.dot(p.cast<double>())), v.push_back(b.dot(p.cast<double>()));
    centre = upperMedian(u) * a + upperMedian(v) * b;
  }
  const int steps = int(std::lround(kAxisSearchHalfWidth / kAxisSearchStep));
  std::vector<Eigen::Vector3d> out;
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) out.push_back(centre + kAxisSearchStep * (i * a + j * b));
  // Nearest the median first: a free turn is found there soonest.
  std::stable_sort(out.begin(), out.end(), [&](const auto& p, const auto& q) { return (p - centre).norm() < (q - centre).norm(); });
  return out;
}

PointCloud thinned(const PointCloud& c) {
  if (c.size() <= kMaxCheckedPoints) return c;
  std::vector<size_t> keep;
  const double step = double(c.size()) / double(kMaxCheckedPoints);
  for (size_t k = 0; k < kMaxCheckedPoints; ++k) keep.push_back(size_t(double(k) * step));
  return c.select(keep);
}

size_t inliersAfterTurn(const PointCloud& source, const VoxelHashMap& map, const Eigen::Isometry3d& T,
                        const Eigen::Vector3d& axis_point, const Eigen::Vector3d& up, double delta_rad) {
  const Eigen::Isometry3d turn = Eigen::Translation3d(axis_point) * Eigen::AngleAxisd(delta_rad, up) * Eigen::Translation3d(-axis_point);
  const Eigen::Isometry3f M = (turn * T).cast<float>();
  size_t n = 0;
  for (const auto& p : source.points) n += map.hasNeighbour(M * p);
  return n;
}

}  // namespace

std::optional<double> turnSharpness(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T, const Eigen::Vector3d& up_in,
                                     const QualityOptions& o, const std::optional<Eigen::Vector3d>& plant_axis_point, double stop_below) {
  if (source.empty() || target.empty() || !(up_in.norm() > 0)) return std::nullopt;
  const Eigen::Vector3d up = up_in.normalized();
  const PointCloud src = thinned(source);
  const std::vector<Eigen::Vector3d> axis_points = candidateAxisPoints(target, up, plant_axis_point);
  const VoxelHashMap map(target.points, o.inlier_distance, (axis_points.size() + 2) * src.size());  // each turn asks again
  const size_t at = inliersAfterTurn(src, map, T, Eigen::Vector3d::Zero(), up, 0.0);
  if (at < o.min_inliers) return std::nullopt;
  const double d = o.turn_probe_deg * M_PI / 180;
  // The freest vertical by the turn one way (a surface of revolution turns freely both ways),
  // then the other way about it.
  size_t turned = 0;
  Eigen::Vector3d freest = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : axis_points) {
    const size_t n = inliersAfterTurn(src, map, T, c, up, d);
    if (n > turned) turned = n, freest = c;
    if (1.0 - double(turned) / double(at) < stop_below) break;  // free enough: the rest cannot change the verdict
  }
  turned = std::max(turned, inliersAfterTurn(src, map, T, freest, up, -d));
  return 1.0 - double(turned) / double(at);
}

void markTurnUnconstrained(RegistrationResult& r, const std::string& why) {
  if (r.verdict == Verdict::Failed) return;
  if (r.verdict == Verdict::Ok) r.cause = VerdictReason::TurnUnconstrained, r.reason = why;
  else r.reason += "; " + why;
  r.verdict = Verdict::Uncertain;
  r.doubts.push_back(VerdictReason::TurnUnconstrained);
}

void checkTurnConstraint(const PointCloud& source, const PointCloud& target, const Eigen::Vector3d& up,
                         const std::optional<Eigen::Vector3d>& plant_axis_point, const QualityOptions& o, RegistrationResult& r) {
  r.turn_sharpness = turnSharpness(source, target, r.T_target_source, up, o, plant_axis_point, o.min_turn_sharpness);
  if (r.verdict == Verdict::Failed || !r.turn_sharpness || *r.turn_sharpness >= o.min_turn_sharpness) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "the turn about the vertical axis is barely constrained (sharpness %.2f: the overlap is round about it, "
                "a pot or a stem)",
                *r.turn_sharpness);
  markTurnUnconstrained(r, buf);
}

}  // namespace plantrec
