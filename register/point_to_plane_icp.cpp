#include "register/point_to_plane_icp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "register/voxel_hash_map.hpp"

namespace plantrec {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();
  Vector6d g = Vector6d::Zero();
  size_t n = 0;
};

// SE(3) increment exp([ω, v]) applied on the left; first order in v (small steps).
Eigen::Isometry3d increment(const Vector6d& x) {
  Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d w = x.head<3>();
  if (w.norm() > 0) d.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  d.translation() = x.tail<3>();
  return d;
}

// Σ w Jᵀ J and Σ w Jᵀ r over the correspondences, with J = [(p' × n)ᵀ, nᵀ] (left perturbation
// of p' = T p), r = n · (p' − q), Geman–McClure weight w = (σ² / (σ² + r²))².
NormalEquations buildSystem(const PointCloud& source, const PointCloud& target, const VoxelHashMap& map,
                            const Eigen::Isometry3f& T, double sigma) {
  constexpr size_t kBlock = 2048;
  const size_t blocks = (source.size() + kBlock - 1) / kBlock;
  std::vector<NormalEquations> partial(blocks);
  const double s2 = sigma * sigma;
#pragma omp parallel for schedule(static)
  for (long b = 0; b < long(blocks); ++b) {
    NormalEquations& ne = partial[size_t(b)];
    const size_t end = std::min(source.size(), size_t(b + 1) * kBlock);
    for (size_t i = size_t(b) * kBlock; i < end; ++i) {
      const Eigen::Vector3f p = T * source.points[i];
      const int j = map.nearest(p);
      if (j < 0) continue;
      const Eigen::Vector3d pd = p.cast<double>(), n = target.normals[size_t(j)].cast<double>();
      const double r = n.dot(pd - target.points[size_t(j)].cast<double>());
      Vector6d J;
      J << pd.cross(n), n;
      const double w = std::pow(s2 / (s2 + r * r), 2);
      ne.H.noalias() += w * J * J.transpose();
      ne.g.noalias() += w * r * J;
      ++ne.n;
    }
  }
  NormalEquations total;  // summed in block order: the same result for any thread count
  for (const auto& p : partial) total.H += p.H, total.g += p.g, total.n += p.n;
  return total;
}

}  // namespace

IcpOutcome pointToPlaneScale(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& initial,
                             const IcpScale& scale) {
  IcpOutcome out;
  out.T_target_source = initial;
  if (source.empty() || target.size() < 3 || !target.hasNormals()) return out;
  const VoxelHashMap map(target.points, scale.max_distance);
  double last_step = 0;
  for (int it = 0; it < scale.max_iterations; ++it) {
    const NormalEquations ne = buildSystem(source, target, map, out.T_target_source.cast<float>(), scale.max_distance / 3);
    ++out.iterations;
    out.correspondences = ne.n;
    if (ne.n < 6) break;
    // Levenberg-style damping keeps a near-degenerate system (a plane, a line) from exploding.
    const Matrix6d H = ne.H + 1e-6 * ne.H.trace() / 6 * Matrix6d::Identity();
    const Vector6d dx = H.ldlt().solve(-ne.g);
    if (!dx.allFinite()) break;
    out.T_target_source = increment(dx) * out.T_target_source;
    // Converged when the motion still to come is below 1e-5 (0.0006°, 0.01 mm): with steps
    // shrinking by a rate ρ = |dx_k| / |dx_k-1| it is |dx_k| ρ / (1 − ρ), a geometric tail. A
    // fixed threshold on the step instead either wastes iterations where ICP converges fast or
    // stops too soon where it crawls (a 1e-4 step threshold cost one turntable pair in the suite).
    const double step = std::max(dx.head<3>().norm(), dx.tail<3>().norm());
    const double rate = last_step > 0 ? step / last_step : 1.0;
    if (step < 1e-5 || (rate < 0.9 && step * rate / (1 - rate) < 1e-5)) break;
    last_step = step;
  }
  return out;
}

IcpOutcome pointToPlaneAboutAxis(const PointCloud& source, const PointCloud& target, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& w, double initial_angle, const IcpScale& scale, double* angle_out) {
  auto turn = [&](double theta) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(theta, w).toRotationMatrix();
    T.translation() = a - T.linear() * a;
    return T;
  };
  IcpOutcome out;
  double theta = initial_angle;
  out.T_target_source = turn(theta);
  if (source.empty() || target.size() < 3 || !target.hasNormals()) return out;
  const VoxelHashMap map(target.points, scale.max_distance);
  const double s2 = std::pow(scale.max_distance / 3, 2);
  constexpr size_t kBlock = 2048;
  const size_t blocks = (source.size() + kBlock - 1) / kBlock;
  for (int it = 0; it < scale.max_iterations; ++it) {
    const Eigen::Isometry3f T = out.T_target_source.cast<float>();
    std::vector<Eigen::Vector3d> partial(blocks, Eigen::Vector3d::Zero());  // Σ w J², Σ w J r, n
#pragma omp parallel for schedule(static)
    for (long b = 0; b < long(blocks); ++b) {
      Eigen::Vector3d& acc = partial[size_t(b)];
      for (size_t i = size_t(b) * kBlock; i < std::min(source.size(), size_t(b + 1) * kBlock); ++i) {
        const Eigen::Vector3f p = T * source.points[i];
        const int j = map.nearest(p);
        if (j < 0) continue;
        const Eigen::Vector3d pd = p.cast<double>(), n = target.normals[size_t(j)].cast<double>();
        const double r = n.dot(pd - target.points[size_t(j)].cast<double>());
        const double J = n.dot(w.cross(pd - a));
        const double wt = std::pow(s2 / (s2 + r * r), 2);
        acc += Eigen::Vector3d(wt * J * J, wt * J * r, 1);
      }
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& p : partial) sum += p;  // block order: any thread count, the same sums
    ++out.iterations;
    out.correspondences = size_t(sum.z());
    if (sum.z() < 3 || !(sum.x() > 0)) break;
    const double step = -sum.y() / sum.x();
    theta += step;
    out.T_target_source = turn(theta);
    if (std::abs(step) < 1e-6) break;
  }
  if (angle_out) *angle_out = theta;
  return out;
}

double pointToPlaneCost(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                        const IcpScale& scale) {
  if (source.empty() || target.empty() || !target.hasNormals()) return 1.0;
  const VoxelHashMap map(target.points, scale.max_distance);
  const Eigen::Isometry3f T = T_target_source.cast<float>();
  const double s2 = std::pow(scale.max_distance / 3, 2);
  double cost = 0;
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector3f p = T * source.points[i];
    const int j = map.nearest(p);
    if (j < 0) {
      cost += 1;
      continue;
    }
    const double r = target.normals[size_t(j)].cast<double>().dot((p - target.points[size_t(j)]).cast<double>());
    cost += r * r / (s2 + r * r);
  }
  return cost / double(source.size());
}

}  // namespace plantrec
