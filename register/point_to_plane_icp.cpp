#include "register/point_to_plane_icp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "capture/turntable_axis.hpp"
#include "register/robust_kernel.hpp"
#include "register/voxel_hash_map.hpp"

namespace plantrec {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The kernel's scale: a third of the correspondence radius, so that a pair at the radius weighs
// (1/10)² of one on the plane.
constexpr double kSigmaPerRadius = 1.0 / 3;
// Levenberg-style damping (a share of the mean diagonal) keeps a near-degenerate system (a
// plane, a line) from exploding.
constexpr double kDamping = 1e-6;
// Converged when the motion still to come is below this (rad and m: 0.0006°, 0.01 mm).
constexpr double kConvergedMotion = 1e-5;
constexpr double kTailRateBelow = 0.9;  // the geometric-tail estimate only where steps shrink
constexpr double kConvergedTurn = 1e-6;  // rad: the 1-DOF fit's last step
constexpr size_t kBlock = 2048;          // source points per block of the parallel sums

// f(sum, p', n, r) for each source point p' = T p that `lookup(p', q, n)` gives a target point q
// (normal n; q in floats, as clouds hold points), r = n · (p' − q) the point-to-plane residual.
// Summed block by block in a fixed order: the same sums whatever the thread count.
template <typename Sum, typename Lookup, typename AddTerm>
Sum sumOverCorrespondences(const PointCloud& source, const Eigen::Isometry3f& T, const Lookup& lookup, const AddTerm& add) {
  const size_t blocks = (source.size() + kBlock - 1) / kBlock;
  std::vector<Sum> partial(blocks);
  // One block (a coarse grid's cloud) is summed on the calling thread: a team of threads for it
  // costs more than the sum.
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (long b = 0; b < long(blocks); ++b) {
    Sum& sum = partial[size_t(b)];
    const size_t end = std::min(source.size(), size_t(b + 1) * kBlock);
    Eigen::Vector3f q;
    Eigen::Vector3d n;
    for (size_t i = size_t(b) * kBlock; i < end; ++i) {
      const Eigen::Vector3f p = T * source.points[i];
      if (!lookup(p, q, n)) continue;
      const Eigen::Vector3d pd = p.cast<double>();
      add(sum, pd, n, n.dot(pd - q.cast<double>()));
    }
  }
  Sum total;
  for (const auto& p : partial) total += p;
  return total;
}

// The nearest target point within the map's radius.
struct NearestInCloud {
  const PointCloud& target;
  const VoxelHashMap& map;
  bool operator()(const Eigen::Vector3f& p, Eigen::Vector3f& q, Eigen::Vector3d& n) const {
    const int j = map.nearest(p);
    if (j < 0) return false;
    q = target.points[size_t(j)], n = target.normals[size_t(j)].cast<double>();
    return true;
  }
};

struct NormalEquations {  // Σ w Jᵀ J, Σ w Jᵀ r, count
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  size_t n = 0;
  NormalEquations& operator+=(const NormalEquations& o) { return H += o.H, g += o.g, n += o.n, *this; }
};
struct TurnEquations {  // the same for one degree of freedom
  double JJ = 0, Jr = 0;
  size_t n = 0;
  TurnEquations& operator+=(const TurnEquations& o) { return JJ += o.JJ, Jr += o.Jr, n += o.n, *this; }
};
struct CostSum {
  double rho = 0;
  size_t n = 0;
  CostSum& operator+=(const CostSum& o) { return rho += o.rho, n += o.n, *this; }
};

// SE(3) increment exp([ω, v]) applied on the left; first order in v (small steps).
Eigen::Isometry3d increment(const Vector6d& x) {
  Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = x.head<3>();
  if (w.norm() > 0) d.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  d.translation() = x.tail<3>();
  return d;
}

// Converged when the motion still to come is below kConvergedMotion: with steps shrinking by a
// rate ρ = |dx_k| / |dx_k-1| it is |dx_k| ρ / (1 − ρ), a geometric tail. A fixed threshold on the
// step instead either wastes iterations where ICP converges fast or stops too soon where it
// crawls (a 1e-4 step threshold cost one turntable pair of the bench's suite).
bool converged(double step, double last_step) {
  const double rate = last_step > 0 ? step / last_step : 1.0;
  return step < kConvergedMotion || (rate < kTailRateBelow && step * rate / (1 - rate) < kConvergedMotion);
}

bool canRefine(const PointCloud& source, const PointCloud& target) {
  return !source.empty() && target.size() >= 3 && target.hasNormals();
}

}  // namespace

// Every iteration of every fit asks for each source point's neighbour again.
IcpTarget::IcpTarget(const PointCloud& target, const IcpScale& scale, size_t source_points, size_t fits)
    : cloud_(target),
      max_distance_(scale.max_distance),
      map_(target.points, scale.max_distance, fits * source_points * size_t(std::max(scale.max_iterations, 0))) {}

IcpOutcome pointToPlaneScale(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                             const IcpScale& scale) {
  if (!canRefine(source, target)) return IcpOutcome{{initial}, 0, 0};
  return pointToPlaneScale(source, IcpTarget(target, scale, source.size()), initial, scale);
}

namespace {

// The nearest point of the allowed views, looked up in the world and brought into the source
// view's frame.
struct NearestOfViews {
  const ViewsInWorld& world;
  const std::vector<uint8_t>& allowed;
  Eigen::Isometry3f T_world_source, T_source_world;
  bool operator()(const Eigen::Vector3f& p, Eigen::Vector3f& q, Eigen::Vector3d& n) const {
    const int j = world.map().nearest(T_world_source * p, allowed);
    if (j < 0) return false;
    q = T_source_world * world.cloud().points[size_t(j)];
    n = (T_source_world.linear() * world.cloud().normals[size_t(j)]).cast<double>();
    return true;
  }
};

// Robust Gauss–Newton from `initial` on the correspondences `lookup` gives.
template <typename Lookup>
IcpOutcome gaussNewton(const PointCloud& source, const Eigen::Isometry3d& initial, const IcpScale& scale, const Lookup& lookup) {
  IcpOutcome out;
  out.T_target_source = initial;
  const GemanMcClure kernel(kSigmaPerRadius * scale.max_distance);
  // J = [(p' × n)ᵀ, nᵀ]: the residual's derivative under a left perturbation of p' = T p.
  auto add = [&](NormalEquations& ne, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double r) {
    Vector6d J;
    J << p.cross(n), n;
    const double w = kernel.weight(r);
    ne.H.noalias() += w * J * J.transpose();
    ne.g.noalias() += w * r * J;
    ++ne.n;
  };
  double last_step = 0;
  for (int it = 0; it < scale.max_iterations; ++it) {
    const auto ne = sumOverCorrespondences<NormalEquations>(source, out.T_target_source.cast<float>(), lookup, add);
    ++out.iterations;
    out.correspondences = ne.n;
    if (ne.n < 6) break;
    const Matrix6d H = ne.H + kDamping * ne.H.trace() / 6 * Matrix6d::Identity();
    const Vector6d dx = H.ldlt().solve(-ne.g);
    if (!dx.allFinite()) break;
    out.T_target_source = increment(dx) * out.T_target_source;
    const double step = std::max(dx.head<3>().norm(), dx.tail<3>().norm());
    if (converged(step, last_step)) break;
    last_step = step;
  }
  return out;
}

}  // namespace

IcpOutcome pointToPlaneScale(const PointCloud& source, const IcpTarget& prepared, const Eigen::Isometry3d& initial,
                             const IcpScale& scale) {
  const PointCloud& target = prepared.cloud();
  if (!canRefine(source, target)) return IcpOutcome{initial, 0, 0};
  if (prepared.maxDistance() != scale.max_distance)
    throw std::invalid_argument("pointToPlaneScale: the target was prepared for another radius");
  return gaussNewton(source, initial, scale, NearestInCloud{target, prepared.map()});
}

namespace {
// The views `use` says, moved into the world, each point labelled with its view.
PointCloud placedInWorld(const std::vector<const PointCloud*>& views, const std::vector<Eigen::Isometry3d>& T,
                         const std::vector<bool>& use, std::vector<uint32_t>& label, std::vector<size_t>& view_points) {
  PointCloud world;
  view_points.assign(views.size(), 0);
  for (size_t j = 0; j < views.size(); ++j)
    if (use[j] && views[j] && views[j]->hasNormals()) view_points[j] = views[j]->size();
  size_t total = 0;
  for (size_t k : view_points) total += k;
  world.points.reserve(total), world.normals.reserve(total), label.reserve(total);
  for (size_t j = 0; j < views.size(); ++j) {
    if (!view_points[j]) continue;
    const Eigen::Isometry3f Tj = T[j].cast<float>();
    for (size_t k = 0; k < views[j]->size(); ++k) {
      world.points.push_back(Tj * views[j]->points[k]);
      world.normals.push_back(Tj.linear() * views[j]->normals[k]);
      label.push_back(uint32_t(j));
    }
  }
  return world;
}
}  // namespace

ViewsInWorld::ViewsInWorld(const std::vector<const PointCloud*>& views, const std::vector<Eigen::Isometry3d>& T_world_view,
                           const std::vector<bool>& use, const IcpScale& scale, size_t source_points, size_t fits)
    : cloud_(placedInWorld(views, T_world_view, use, label_, view_points_)),
      max_distance_(scale.max_distance),
      map_(cloud_.points, label_, scale.max_distance, fits * source_points * size_t(std::max(scale.max_iterations, 0))) {}

size_t ViewsInWorld::pointsOf(const std::vector<uint8_t>& allowed) const {
  if (allowed.size() != view_points_.size())
    throw std::invalid_argument("ViewsInWorld: one allowed flag per view (" + std::to_string(view_points_.size()) + "), got " +
                                std::to_string(allowed.size()));
  size_t n = 0;
  for (size_t j = 0; j < view_points_.size(); ++j) n += allowed[j] ? view_points_[j] : 0;
  return n;
}

IcpOutcome pointToPlaneOntoViews(const PointCloud& source, const Eigen::Isometry3d& T_world_source, const ViewsInWorld& world,
                                 const std::vector<uint8_t>& allowed, const Eigen::Isometry3d& initial, const IcpScale& scale) {
  if (world.pointsOf(allowed) < 3 || source.empty()) return IcpOutcome{initial, 0, 0};  // pointsOf checks `allowed` too
  if (world.maxDistance() != scale.max_distance)
    throw std::invalid_argument("pointToPlaneOntoViews: the views were prepared for another radius");
  const Eigen::Isometry3f T = T_world_source.cast<float>();
  return gaussNewton(source, initial, scale, NearestOfViews{world, allowed, T, T.inverse()});
}

IcpOutcome pointToPlaneAboutAxis(const PointCloud& source, const PointCloud& target, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& w, double initial_angle, const IcpScale& scale, double* angle_out) {
  TurntableAxis axis;  // p' = R_ω(θ) (p − a) + a
  axis.point = a, axis.direction = w;
  IcpOutcome out;
  double theta = initial_angle;
  out.T_target_source = axis.turn(theta);
  if (!canRefine(source, target)) return out;
  const IcpTarget prepared(target, scale, source.size());
  const GemanMcClure kernel(kSigmaPerRadius * scale.max_distance);
  // ∂p'/∂θ = ω × (p' − a), so J = n · (ω × (p' − a)).
  auto add = [&](TurnEquations& te, const Eigen::Vector3d& p, const Eigen::Vector3d& n, double r) {
    const double J = n.dot(w.cross(p - a)), wt = kernel.weight(r);
    te.JJ += wt * J * J, te.Jr += wt * J * r, ++te.n;
  };
  for (int it = 0; it < scale.max_iterations; ++it) {
    const auto te =
        sumOverCorrespondences<TurnEquations>(source, out.T_target_source.cast<float>(), NearestInCloud{target, prepared.map()}, add);
    ++out.iterations;
    out.correspondences = te.n;
    if (te.n < 3 || !(te.JJ > 0)) break;
    const double step = -te.Jr / te.JJ;
    theta += step;
    out.T_target_source = axis.turn(theta);
    if (std::abs(step) < kConvergedTurn) break;
  }
  if (angle_out) *angle_out = theta;
  return out;
}

double pointToPlaneCost(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                        const IcpScale& scale) {
  if (source.empty() || target.empty() || !target.hasNormals()) return 1.0;
  const VoxelHashMap map(target.points, scale.max_distance);
  const GemanMcClure kernel(kSigmaPerRadius * scale.max_distance);
  auto add = [&](CostSum& c, const Eigen::Vector3d&, const Eigen::Vector3d&, double r) { c.rho += kernel.rho(r), ++c.n; };
  const auto c = sumOverCorrespondences<CostSum>(source, T_target_source.cast<float>(), NearestInCloud{target, map}, add);
  return (c.rho + double(source.size() - c.n)) / double(source.size());  // ρ = 1 without a correspondence
}

}  // namespace plantrec
