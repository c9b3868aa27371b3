#include "fuse/pose_graph.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <numeric>

namespace plantrec {
namespace {

// r = L ᵀ [2 vec(q_err); t_err] with T_err = Z⁻¹ · T_j⁻¹ · T_i (identity when the edge holds)
// and L the Cholesky factor of the information matrix (so |r|² = eᵀ Ω e).
struct RelativePoseCost {
  RelativePoseCost(const Eigen::Isometry3d& Z, const Eigen::Matrix<double, 6, 6>& sqrt_info)
      : q_z(Z.rotation()), t_z(Z.translation()), L(sqrt_info) {}
  template <typename T>
  bool operator()(const T* qi_, const T* ti_, const T* qj_, const T* tj_, T* res) const {
    const Eigen::Map<const Eigen::Quaternion<T>> qi(qi_), qj(qj_);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ti(ti_), tj(tj_);
    // T_j⁻¹ T_i
    const Eigen::Quaternion<T> q_ji = qj.conjugate() * qi;
    const Eigen::Matrix<T, 3, 1> t_ji = qj.conjugate() * (ti - tj);
    // Z⁻¹ (T_j⁻¹ T_i)
    const Eigen::Quaternion<T> qz_inv = q_z.conjugate().template cast<T>();
    const Eigen::Quaternion<T> q_err = qz_inv * q_ji;
    const Eigen::Matrix<T, 3, 1> t_err = qz_inv * (t_ji - t_z.template cast<T>());
    Eigen::Matrix<T, 6, 1> e;
    e << T(2.0) * q_err.vec(), t_err;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(res);
    r = L.template cast<T>() * e;
    return true;
  }
  Eigen::Quaterniond q_z;
  Eigen::Vector3d t_z;
  Eigen::Matrix<double, 6, 6> L;
};

// A prior holding node i at a known pose.
struct PriorCost {
  PriorCost(const Eigen::Isometry3d& P, double weight) : q_p(P.rotation()), t_p(P.translation()), w(weight) {}
  template <typename T>
  bool operator()(const T* q_, const T* t_, T* res) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_);
    const Eigen::Quaternion<T> q_err = q_p.conjugate().template cast<T>() * q;
    for (int k = 0; k < 3; ++k) res[k] = T(w) * T(2.0) * q_err.vec()[k];
    for (int k = 0; k < 3; ++k) res[3 + k] = T(w) * (t[k] - T(t_p[k]));
    return true;
  }
  Eigen::Quaterniond q_p;
  Eigen::Vector3d t_p;
  double w;
};

int find(std::vector<int>& parent, int x) {
  while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
  return x;
}

}  // namespace

PoseGraphResult optimizePoseGraph(const std::vector<Eigen::Isometry3d>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphOptions& o) {
  const size_t n = initial.size();
  PoseGraphResult out;
  out.T_world_cam = initial;
  out.edge_kept.assign(edges.size(), true);
  out.edge_rotation_error_deg.assign(edges.size(), 0.0);
  out.edge_translation_error_m.assign(edges.size(), 0.0);
  if (n == 0) return out;
  bool has_priors = false;
  for (const auto& p : o.priors) has_priors = has_priors || p.has_value();

  for (int pass = 0; pass <= o.prune_passes; ++pass) {
    std::vector<Eigen::Quaterniond> q(n);
    std::vector<Eigen::Vector3d> t(n);
    for (size_t i = 0; i < n; ++i) q[i] = Eigen::Quaterniond(out.T_world_cam[i].rotation()), t[i] = out.T_world_cam[i].translation();
    ceres::Problem problem;
    for (size_t i = 0; i < n; ++i) {
      problem.AddParameterBlock(q[i].coeffs().data(), 4, new ceres::EigenQuaternionManifold);
      problem.AddParameterBlock(t[i].data(), 3);
    }
    for (size_t e = 0; e < edges.size(); ++e) {
      if (!out.edge_kept[e]) continue;
      const PoseGraphEdge& E = edges[e];
      const Eigen::Matrix<double, 6, 6> info = E.information + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity();
      const Eigen::Matrix<double, 6, 6> L = info.llt().matrixU();  // Lᵀ L = Ω
      auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 4, 3, 4, 3>(new RelativePoseCost(E.T_target_source, L));
      problem.AddResidualBlock(cost, new ceres::CauchyLoss(o.cauchy_scale), q[size_t(E.source)].coeffs().data(),
                               t[size_t(E.source)].data(), q[size_t(E.target)].coeffs().data(), t[size_t(E.target)].data());
    }
    if (has_priors) {
      for (size_t i = 0; i < n && i < o.priors.size(); ++i)
        if (o.priors[i])
          problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 6, 4, 3>(new PriorCost(*o.priors[i], o.prior_weight)),
                                   nullptr, q[i].coeffs().data(), t[i].data());
    } else {
      problem.SetParameterBlockConstant(q[0].coeffs().data());  // the gauge: view 0 stays put
      problem.SetParameterBlockConstant(t[0].data());
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.max_num_iterations = 100;
    so.num_threads = 1;  // deterministic
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    out.iterations += int(summary.iterations.size());
    out.solver_report = summary.BriefReport();
    for (size_t i = 0; i < n; ++i) {
      out.T_world_cam[i] = Eigen::Isometry3d::Identity();
      out.T_world_cam[i].linear() = q[i].normalized().toRotationMatrix();
      out.T_world_cam[i].translation() = t[i];
    }
    // Pruning: edges the solution contradicts are switched off, and the graph solved again.
    bool pruned = false;
    for (size_t e = 0; e < edges.size(); ++e) {
      const PoseGraphEdge& E = edges[e];
      const Eigen::Isometry3d solved = out.T_world_cam[size_t(E.target)].inverse() * out.T_world_cam[size_t(E.source)];
      const Eigen::Isometry3d diff = E.T_target_source.inverse() * solved;
      out.edge_rotation_error_deg[e] = Eigen::AngleAxisd(diff.rotation()).angle() * 180 / M_PI;
      out.edge_translation_error_m[e] = diff.translation().norm();
      if (out.edge_kept[e] && pass < o.prune_passes &&
          (out.edge_rotation_error_deg[e] > o.prune_rotation_deg || out.edge_translation_error_m[e] > o.prune_translation_m)) {
        out.edge_kept[e] = false;
        pruned = true;
      }
    }
    if (!pruned) break;
  }

  // Connected components over the kept edges.
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t e = 0; e < edges.size(); ++e)
    if (out.edge_kept[e]) parent[size_t(find(parent, edges[e].source))] = find(parent, edges[e].target);
  std::vector<int> root_index(n, -1);
  const int root0 = find(parent, 0);
  out.components.push_back({});
  root_index[size_t(root0)] = 0;
  for (size_t i = 0; i < n; ++i) {
    const int r = find(parent, int(i));
    if (root_index[size_t(r)] < 0) root_index[size_t(r)] = int(out.components.size()), out.components.push_back({});
    out.components[size_t(root_index[size_t(r)])].push_back(int(i));
  }
  return out;
}

}  // namespace plantrec
