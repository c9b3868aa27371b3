#include "fuse/pose_graph.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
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

// A view's floor plane against the world's: with T = (R, t) the view's pose and the world plane
// n_w·X + d_w = 0, the plane in the camera frame is (Rᵀ n_w, n_w·t + d_w);
// r = [(Rᵀ n_w − n_meas) / σ_n; (n_w·t + d_w − d_meas) / σ_d].
struct FloorPlaneCost {
  FloorPlaneCost(const Eigen::Vector4d& plane, double sigma_n, double sigma_d)
      : n(plane.head<3>()), d(plane[3]), wn(1 / sigma_n), wd(1 / sigma_d) {}
  template <typename T>
  bool operator()(const T* q_, const T* t_, const T* nw_, const T* dw_, T* res) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(q_);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(t_), nw(nw_);
    const Eigen::Matrix<T, 3, 1> nc = q.conjugate() * nw;
    for (int k = 0; k < 3; ++k) res[k] = T(wn) * (nc[k] - T(n[k]));
    res[3] = T(wd) * (nw.dot(t) + dw_[0] - T(d));
    return true;
  }
  Eigen::Vector3d n;
  double d, wn, wd;
};

// The world floor to start from: of the views' planes placed with the initial poses, the one
// that most others agree with (PoseGraphOptions::floor_agree_*), if min_floor_views agree at
// least; `agreeing` marks them.
std::optional<Eigen::Vector4d> floorStart(const std::vector<Eigen::Isometry3d>& initial,
                                          const std::vector<std::optional<Eigen::Vector4d>>& planes, const PoseGraphOptions& o,
                                          std::vector<bool>& agreeing) {
  const size_t n = initial.size();
  std::vector<Eigen::Vector4d> world(n, Eigen::Vector4d::Zero());
  std::vector<bool> seen(n, false);
  for (size_t i = 0; i < n && i < planes.size(); ++i)
    if (planes[i] && planes[i]->allFinite()) {
      const Eigen::Vector3d nw = initial[i].linear() * planes[i]->head<3>();
      world[i] << nw, (*planes[i])[3] - nw.dot(initial[i].translation());
      seen[i] = true;
    }
  auto agree = [&](size_t a, size_t b) {
    return seen[a] && seen[b] && world[a].head<3>().dot(world[b].head<3>()) > std::cos(o.floor_agree_deg * M_PI / 180) &&
           std::abs(world[a][3] - world[b][3]) < o.floor_agree_m;
  };
  size_t best = n, best_count = 0;
  for (size_t a = 0; a < n; ++a) {
    size_t count = 0;
    for (size_t b = 0; b < n; ++b) count += agree(a, b);
    if (count > best_count) best = a, best_count = count;
  }
  if (best_count < size_t(o.min_floor_views)) return std::nullopt;
  for (size_t b = 0; b < n; ++b) agreeing[b] = agree(best, b);
  return world[best];
}

int find(std::vector<int>& parent, int x) {
  while (parent[size_t(x)] != x) x = parent[size_t(x)] = parent[size_t(parent[size_t(x)])];
  return x;
}

// An information matrix is positive semi-definite; this much on the diagonal makes its Cholesky
// factor exist (a degenerate pair's Ω has a zero eigenvalue) without weighing anything.
constexpr double kInformationRegularisation = 1e-9;

// The unknowns of one solve: per view a unit quaternion (on its manifold) and a translation,
// and the world floor (a unit normal on its sphere, an offset).
struct GraphState {
  std::vector<Eigen::Quaterniond> q;
  std::vector<Eigen::Vector3d> t;
  Eigen::Vector3d floor_n = Eigen::Vector3d::UnitZ();
  double floor_d = 0;

  void setPoses(const std::vector<Eigen::Isometry3d>& T) {
    q.resize(T.size()), t.resize(T.size());
    for (size_t i = 0; i < T.size(); ++i) q[i] = Eigen::Quaterniond(T[i].rotation()), t[i] = T[i].translation();
  }
  Eigen::Isometry3d pose(size_t i) const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q[i].normalized().toRotationMatrix();
    T.translation() = t[i];
    return T;
  }
};

void addEdges(ceres::Problem& problem, GraphState& s, const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& kept,
              const PoseGraphOptions& o) {
  for (size_t e = 0; e < edges.size(); ++e) {
    if (!kept[e]) continue;
    const PoseGraphEdge& E = edges[e];
    const Eigen::Matrix<double, 6, 6> info = E.information + kInformationRegularisation * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 6> L = info.llt().matrixU();  // Lᵀ L = Ω
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 4, 3, 4, 3>(new RelativePoseCost(E.T_target_source, L));
    const size_t i = size_t(E.source), j = size_t(E.target);
    problem.AddResidualBlock(cost, new ceres::CauchyLoss(o.cauchy_scale), s.q[i].coeffs().data(), s.t[i].data(),
                             s.q[j].coeffs().data(), s.t[j].data());
  }
}

// The floor planes of the views still in it and linked by a kept edge (a view without one is
// not placed by the floor alone).
void addFloor(ceres::Problem& problem, GraphState& s, const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& kept,
              const PoseGraphInputs& in, const std::vector<bool>& floor_kept, const PoseGraphOptions& o) {
  std::vector<bool> linked(s.q.size(), false);
  for (size_t e = 0; e < edges.size(); ++e)
    if (kept[e]) linked[size_t(edges[e].source)] = linked[size_t(edges[e].target)] = true;
  bool with_floor = false;
  for (size_t i = 0; i < s.q.size(); ++i) {
    if (!floor_kept[i] || !linked[i]) continue;
    if (!with_floor) {
      problem.AddParameterBlock(s.floor_n.data(), 3, new ceres::SphereManifold<3>);
      problem.AddParameterBlock(&s.floor_d, 1);
      with_floor = true;
    }
    auto* cost = new ceres::AutoDiffCostFunction<FloorPlaneCost, 4, 4, 3, 3, 1>(
        new FloorPlaneCost(*in.floor_planes[i], o.floor_sigma_deg * M_PI / 180, o.floor_sigma_m));
    problem.AddResidualBlock(cost, new ceres::CauchyLoss(o.cauchy_scale), s.q[i].coeffs().data(), s.t[i].data(),
                             s.floor_n.data(), &s.floor_d);
  }
}

// The gauge: the known poses where there are any, else view 0 stays put.
void addGauge(ceres::Problem& problem, GraphState& s, const PoseGraphInputs& in, const PoseGraphOptions& o) {
  const bool has_priors = std::any_of(in.priors.begin(), in.priors.end(), [](const auto& p) { return p.has_value(); });
  if (!has_priors) {
    problem.SetParameterBlockConstant(s.q[0].coeffs().data());
    problem.SetParameterBlockConstant(s.t[0].data());
    return;
  }
  for (size_t i = 0; i < s.q.size() && i < in.priors.size(); ++i)
    if (in.priors[i])
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 6, 4, 3>(new PriorCost(*in.priors[i], o.prior_weight)),
                               nullptr, s.q[i].coeffs().data(), s.t[i].data());
}

// One solve over the kept edges and floor planes, from and into out.T_world_cam.
void solveOnce(const std::vector<PoseGraphEdge>& edges, const PoseGraphInputs& in, const PoseGraphOptions& o, GraphState& s,
               PoseGraphResult& out) {
  s.setPoses(out.T_world_cam);
  ceres::Problem problem;
  for (size_t i = 0; i < s.q.size(); ++i) {
    problem.AddParameterBlock(s.q[i].coeffs().data(), 4, new ceres::EigenQuaternionManifold);
    problem.AddParameterBlock(s.t[i].data(), 3);
  }
  addEdges(problem, s, edges, out.edge_kept, o);
  addFloor(problem, s, edges, out.edge_kept, in, out.floor_kept, o);
  addGauge(problem, s, in, o);
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = 1;  // deterministic
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.iterations += int(summary.iterations.size());
  out.solver_report = summary.BriefReport();
  for (size_t i = 0; i < s.q.size(); ++i) out.T_world_cam[i] = s.pose(i);
}

// Each edge's disagreement with the solution; with `prune`, edges past the thresholds are
// switched off. Returns whether any was.
bool measureEdges(const std::vector<PoseGraphEdge>& edges, const PoseGraphOptions& o, bool prune, PoseGraphResult& out) {
  bool pruned = false;
  for (size_t e = 0; e < edges.size(); ++e) {
    const PoseGraphEdge& E = edges[e];
    const Eigen::Isometry3d solved = out.T_world_cam[size_t(E.target)].inverse() * out.T_world_cam[size_t(E.source)];
    const Eigen::Isometry3d diff = E.T_target_source.inverse() * solved;
    out.edge_rotation_error_deg[e] = Eigen::AngleAxisd(diff.rotation()).angle() * 180 / M_PI;
    out.edge_translation_error_m[e] = diff.translation().norm();
    if (prune && out.edge_kept[e] &&
        (out.edge_rotation_error_deg[e] > o.prune_rotation_deg || out.edge_translation_error_m[e] > o.prune_translation_m))
      out.edge_kept[e] = false, pruned = true;
  }
  return pruned;
}

// Views whose plane is not the floor the others agree on (a wall, a table) leave the floor.
bool pruneFloors(const PoseGraphInputs& in, const PoseGraphOptions& o, const GraphState& s, PoseGraphResult& out) {
  bool pruned = false;
  for (size_t i = 0; i < out.T_world_cam.size(); ++i) {
    if (!out.floor_kept[i]) continue;
    const Eigen::Vector4d& m = *in.floor_planes[i];
    const Eigen::Vector3d nc = out.T_world_cam[i].linear().transpose() * s.floor_n;
    const double angle = std::acos(std::clamp(nc.dot(m.head<3>()), -1.0, 1.0)) * 180 / M_PI;
    const double dd = std::abs(s.floor_n.dot(out.T_world_cam[i].translation()) + s.floor_d - m[3]);
    if (angle > o.floor_prune_deg || dd > o.floor_prune_m) out.floor_kept[i] = false, pruned = true;
  }
  return pruned;
}

// Connected components over the kept edges; [0] holds view 0.
std::vector<std::vector<int>> components(size_t n, const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& kept) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t e = 0; e < edges.size(); ++e)
    if (kept[e]) parent[size_t(find(parent, edges[e].source))] = find(parent, edges[e].target);
  std::vector<std::vector<int>> out(1);
  std::vector<int> root_index(n, -1);
  root_index[size_t(find(parent, 0))] = 0;
  for (size_t i = 0; i < n; ++i) {
    const int r = find(parent, int(i));
    if (root_index[size_t(r)] < 0) root_index[size_t(r)] = int(out.size()), out.push_back({});
    out[size_t(root_index[size_t(r)])].push_back(int(i));
  }
  return out;
}

}  // namespace

PoseGraphResult optimizePoseGraph(const std::vector<Eigen::Isometry3d>& initial, const std::vector<PoseGraphEdge>& edges,
                                  const PoseGraphInputs& in, const PoseGraphOptions& o) {
  const size_t n = initial.size();
  PoseGraphResult out;
  out.T_world_cam = initial;
  out.edge_kept.assign(edges.size(), true);
  out.edge_rotation_error_deg.assign(edges.size(), 0.0);
  out.edge_translation_error_m.assign(edges.size(), 0.0);
  if (n == 0) return out;
  out.floor_kept.assign(n, false);
  GraphState s;
  if (const auto start = floorStart(initial, in.floor_planes, o, out.floor_kept)) s.floor_n = start->head<3>(), s.floor_d = (*start)[3];
  // Solve, switch off what the solution contradicts, solve again: prune_passes times at most.
  for (int pass = 0; pass <= o.prune_passes; ++pass) {
    solveOnce(edges, in, o, s, out);
    const bool prune = pass < o.prune_passes;
    const bool edges_pruned = measureEdges(edges, o, prune, out);
    const bool floors_pruned = prune && pruneFloors(in, o, s, out);
    if (!edges_pruned && !floors_pruned) break;
  }
  if (std::count(out.floor_kept.begin(), out.floor_kept.end(), true) >= o.min_floor_views)
    out.floor_world = Eigen::Vector4d(s.floor_n.x(), s.floor_n.y(), s.floor_n.z(), s.floor_d);
  out.components = components(n, edges, out.edge_kept);
  return out;
}

}  // namespace plantrec
