#include "register/robust_pose.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <set>

#include "capture/random.hpp"

namespace plantrec {

Eigen::Isometry3d weightedRigidTransform(const std::vector<PointPair>& pairs, const std::vector<double>& w) {
  double W = 0;
  Eigen::Vector3d ms = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < pairs.size(); ++i) W += w[i], ms += w[i] * pairs[i].source, mt += w[i] * pairs[i].target;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (!(W > 0)) return T;
  ms /= W, mt /= W;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // cross-covariance Σ w (t − t̄)(s − s̄)ᵀ
  for (size_t i = 0; i < pairs.size(); ++i) S += w[i] * (pairs[i].target - mt) * (pairs[i].source - ms).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;  // no reflections
  T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T.translation() = mt - T.linear() * ms;
  return T;
}

std::vector<int> tupleTest(const std::vector<PointPair>& pairs, uint64_t seed, int trials, double tau) {
  const int n = int(pairs.size());
  if (n < 3) return {};
  SeededRng rng(seed);
  std::vector<char> keep(size_t(n), 0);
  auto consistent = [&](int a, int b) {
    const double ds = (pairs[size_t(a)].source - pairs[size_t(b)].source).norm();
    const double dt = (pairs[size_t(a)].target - pairs[size_t(b)].target).norm();
    return ds > 0 && dt > 0 && ds / dt > tau && dt / ds > tau;
  };
  for (int t = 0; t < trials; ++t) {
    const int a = rng.uniformInt(0, n - 1), b = rng.uniformInt(0, n - 1), c = rng.uniformInt(0, n - 1);
    if (a == b || b == c || a == c) continue;
    if (consistent(a, b) && consistent(b, c) && consistent(a, c)) keep[size_t(a)] = keep[size_t(b)] = keep[size_t(c)] = 1;
  }
  std::vector<int> out;
  for (int i = 0; i < n; ++i)
    if (keep[size_t(i)]) out.push_back(i);
  return out;
}

RobustPose gncTruncatedLeastSquares(const std::vector<PointPair>& pairs, double noise_bound, int max_iterations) {
  RobustPose out;
  const size_t n = pairs.size();
  out.weights.assign(n, 1.0);
  if (n < 3) return out;
  const double c2 = noise_bound * noise_bound;
  std::vector<double> r2(n);
  auto residuals = [&] {
    for (size_t i = 0; i < n; ++i) r2[i] = (out.T_target_source * pairs[i].source - pairs[i].target).squaredNorm();
  };
  out.T_target_source = weightedRigidTransform(pairs, out.weights);
  residuals();
  const double r2max = *std::max_element(r2.begin(), r2.end());
  if (r2max <= c2) {  // every pair already fits
    out.inliers = int(n);
    return out;
  }
  // Start nearly convex (μ small) and move towards the truncated quadratic (μ → ∞).
  double mu = c2 / std::max(2 * r2max - c2, 1e-12);
  for (int it = 0; it < max_iterations; ++it) {
    ++out.iterations;
    // The weights minimise the GNC surrogate of TLS (Yang et al. 2020, eq. 14).
    const double lo = mu / (mu + 1) * c2, hi = (mu + 1) / mu * c2;
    double change = 0;
    for (size_t i = 0; i < n; ++i) {
      double w;
      if (r2[i] <= lo) w = 1;
      else if (r2[i] >= hi) w = 0;
      else w = noise_bound * std::sqrt(mu * (mu + 1) / r2[i]) - mu;
      change += std::abs(w - out.weights[i]);
      out.weights[i] = w;
    }
    out.T_target_source = weightedRigidTransform(pairs, out.weights);
    residuals();
    if (change < 1e-6 * double(n) && it > 0) break;
    mu *= 1.4;
    if (mu > 1e6) break;
  }
  out.inliers = int(std::count_if(out.weights.begin(), out.weights.end(), [](double w) { return w > 0.5; }));
  return out;
}

}  // namespace plantrec
