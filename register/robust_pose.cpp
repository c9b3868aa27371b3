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

std::vector<Eigen::Isometry3d> gravityAlignedRansac(const std::vector<PointPair>& pairs, const Eigen::Vector3d& su,
                                                    const Eigen::Vector3d& tu, double inlier_distance, uint64_t seed,
                                                    int samples, int keep) {
  const int n = int(pairs.size());
  if (n < 2) return {};
  const Eigen::Vector3d up = tu.normalized();
  const Eigen::Matrix3d R_up = Eigen::Quaterniond::FromTwoVectors(su.normalized(), up).toRotationMatrix();
  std::vector<Eigen::Vector3d> s(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) s[size_t(i)] = R_up * pairs[size_t(i)].source;
  auto horizontal = [&](const Eigen::Vector3d& d) { return Eigen::Vector3d(d - d.dot(up) * up); };
  const double d2 = inlier_distance * inlier_distance;
  struct Hypothesis {
    int support;
    Eigen::Isometry3d T;
  };
  std::vector<Hypothesis> found;
  SeededRng rng(seed);
  for (int it = 0; it < samples; ++it) {
    const int a = rng.uniformInt(0, n - 1), b = rng.uniformInt(0, n - 1);
    if (a == b) continue;
    const Eigen::Vector3d ds = s[size_t(b)] - s[size_t(a)], dt = pairs[size_t(b)].target - pairs[size_t(a)].target;
    // The two pairs must be rigidly consistent: same height difference, same horizontal length.
    if (std::abs(ds.dot(up) - dt.dot(up)) > 2 * inlier_distance) continue;
    const Eigen::Vector3d hs = horizontal(ds), ht = horizontal(dt);
    if (hs.norm() < 5 * inlier_distance || std::abs(hs.norm() - ht.norm()) > 2 * inlier_distance) continue;
    const double yaw = std::atan2(hs.cross(ht).dot(up), hs.dot(ht));
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, up).toRotationMatrix() * R_up;
    T.translation() = 0.5 * (pairs[size_t(a)].target + pairs[size_t(b)].target) -
                      T.linear() * 0.5 * (pairs[size_t(a)].source + pairs[size_t(b)].source);
    int support = 0;
    for (int i = 0; i < n; ++i) support += (T * pairs[size_t(i)].source - pairs[size_t(i)].target).squaredNorm() < d2;
    if (support < 3) continue;
    // Keep distinct hypotheses: a near-duplicate of a better one is dropped.
    bool duplicate = false;
    for (auto& h : found) {
      const double dr = Eigen::AngleAxisd(h.T.linear().transpose() * T.linear()).angle();
      if (dr < 10 * M_PI / 180 && (h.T.translation() - T.translation()).norm() < 5 * inlier_distance) {
        if (support > h.support) h = {support, T};
        duplicate = true;
        break;
      }
    }
    if (!duplicate) found.push_back({support, T});
  }
  std::stable_sort(found.begin(), found.end(), [](const Hypothesis& x, const Hypothesis& y) { return x.support > y.support; });
  std::vector<Eigen::Isometry3d> out;
  for (size_t k = 0; k < found.size() && int(k) < keep; ++k) {
    std::vector<double> w(pairs.size(), 0.0);
    for (size_t i = 0; i < pairs.size(); ++i) w[i] = (found[k].T * pairs[i].source - pairs[i].target).squaredNorm() < d2;
    out.push_back(weightedRigidTransform(pairs, w));
  }
  return out;
}

}  // namespace plantrec
