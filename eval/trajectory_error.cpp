#include "eval/trajectory_error.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace plantrec {

TrajectoryError trajectoryError(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& truth,
                                const std::vector<bool>& use) {
  if (est.size() != truth.size()) throw std::invalid_argument("trajectoryError: the trajectories differ in length");
  std::vector<size_t> idx;
  for (size_t i = 0; i < est.size(); ++i)
    if (use.empty() || use[i]) idx.push_back(i);
  TrajectoryError out;
  if (idx.empty()) return out;
  // Umeyama needs camera centres that span a plane: for a short, nearly straight trajectory the
  // rotation about its line is undetermined, so the estimate is anchored on its first view.
  Eigen::Matrix3Xd a(3, idx.size()), b(3, idx.size());
  for (size_t k = 0; k < idx.size(); ++k) a.col(long(k)) = est[idx[k]].translation(), b.col(long(k)) = truth[idx[k]].translation();
  const Eigen::Matrix3Xd centred = b.colwise() - b.rowwise().mean();
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(centred * centred.transpose() / double(idx.size())).eigenvalues();
  if (idx.size() >= 3 && spread(1) > 1e-4) {  // second axis of the centres over 1 cm (std)
    out.T_truth_estimate.matrix() = Eigen::umeyama(a, b, false);  // Umeyama 1991, no scale
  } else {
    out.T_truth_estimate = truth[idx[0]] * est[idx[0]].inverse();  // too few centres: anchor on the first
  }
  double se = 0;
  for (size_t k = 0; k < idx.size(); ++k) {
    const Eigen::Isometry3d aligned = out.T_truth_estimate * est[idx[k]];
    const PoseError e = poseError(aligned, truth[idx[k]]);
    out.per_view.push_back(e);
    out.views.push_back(int(idx[k]));
    se += e.translation_mm * e.translation_mm;
    out.max_rotation_deg = std::max(out.max_rotation_deg, e.rotation_deg);
    out.max_translation_mm = std::max(out.max_translation_mm, e.translation_mm);
  }
  out.ate_rmse_mm = std::sqrt(se / double(idx.size()));
  return out;
}

std::vector<double> surfaceDisplacementMm(const std::vector<Eigen::Isometry3d>& est, const std::vector<Eigen::Isometry3d>& truth,
                                          const TrajectoryError& error, const std::vector<Eigen::Vector3f>& points) {
  std::vector<double> out;
  for (int v : error.views) {
    const Eigen::Isometry3d moved = error.T_truth_estimate * est[size_t(v)] * truth[size_t(v)].inverse();
    double se = 0;
    for (const auto& p : points) se += (moved * p.cast<double>() - p.cast<double>()).squaredNorm();
    out.push_back(points.empty() ? 0.0 : 1000 * std::sqrt(se / double(points.size())));
  }
  return out;
}

}  // namespace plantrec
