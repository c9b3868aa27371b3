#include "register/point_to_plane_icp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// f(sum, p', n, r) for each source point p' = T p with a target neighbour q (normal n) within
// the map's radius, r = n · (p' − q) the point-to-plane residual. Summed block by block in a
// fixed order: the same sums whatever the thread count.
template <typename Sum, typename AddTerm>
Sum sumOverCorrespondences(const PointCloud& source, const PointCloud& target, const VoxelHashMap& map,
                           const Eigen::Isometry3f& T, const AddTerm& add) {
  const size_t blocks = (source.size() + kBlock - 1) / kBlock;
  std::vector<Sum> partial(blocks);
  // One block (a coarse grid's cloud) is summed on the calling thread: a team of threads for it
  // costs more than the sum.
#pragma omp parallel for schedule(static) if (blocks > 1)
  for (long b = 0; b < long(blocks); ++b) {
    Sum& sum = partial[size_t(b)];
    const size_t end = std::min(source.size(), size_t(b + 1) * kBlock);
    for (size_t i = size_t(b) * kBlock; i < end; ++i) {
      const Eigen::Vector3f p = T * source.points[i];
      const int j = map.nearest(p);
      if (j < 0) continue;
      const Eigen::Vector3d pd = p.cast<double>(), n = target.normals[size_t(j)].cast<double>();
      add(sum, pd, n, n.dot(pd - target.points[size_t(j)].cast<double>()));
    }
  }
  Sum total;
  for (const auto& p : partial) total += p;
  return total;
}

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

IcpOutcome pointToPlaneScale(const PointCloud& source, const IcpTarget& prepared, const Eigen::Isometry3d& initial,
                             const IcpScale& scale) {
  IcpOutcome out;
  out.T_target_source = initial;
  const PointCloud& target = prepared.cloud();
  if (!canRefine(source, target)) return out;
  if (prepared.maxDistance() != scale.max_distance)
    throw std::invalid_argument("pointToPlaneScale: the target was prepared for another radius");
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
    const auto ne =
        sumOverCorrespondences<NormalEquations>(source, target, prepared.map(), out.T_target_source.cast<float>(), add);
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
        sumOverCorrespondences<TurnEquations>(source, target, prepared.map(), out.T_target_source.cast<float>(), add);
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
  const auto c = sumOverCorrespondences<CostSum>(source, target, map, T_target_source.cast<float>(), add);
  return (c.rho + double(source.size() - c.n)) / double(source.size());  // ρ = 1 without a correspondence
}

}  // namespace plantrec
