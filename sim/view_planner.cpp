#include "sim/view_planner.hpp"

#include <cmath>
#include <stdexcept>

#include "capture/random.hpp"

namespace plantrec {

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = target - eye;
  if (!(z.norm() > 1e-9)) throw std::invalid_argument("lookAt: the camera stands at its target");
  const Eigen::Vector3d zc = z.normalized();
  const Eigen::Vector3d xc = zc.cross(Eigen::Vector3d::UnitZ());  // right = forward x up
  if (xc.norm() < 1e-6) throw std::invalid_argument("lookAt: a view straight up or down has no defined image up");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = xc.normalized();
  T.linear().col(2) = zc;
  T.linear().col(1) = zc.cross(T.linear().col(0));  // down
  T.translation() = eye;
  return T;
}

std::vector<Eigen::Isometry3d> planOrbit(const OrbitPlan& p, uint64_t seed) {
  if (p.views_per_ring < 1 || p.ring_heights.empty() || !(p.radius > 0))
    throw std::invalid_argument("orbit plan needs at least one view, one ring and a positive radius");
  SeededRng rng(seed ^ 0x0b17u);
  std::vector<Eigen::Isometry3d> views;
  for (size_t r = 0; r < p.ring_heights.size(); ++r) {
    for (int k = 0; k < p.views_per_ring; ++k) {
      const double az = (p.start_azimuth_deg + double(r) * p.ring_offset_deg) * M_PI / 180.0 + 2 * M_PI * double(k) / p.views_per_ring;
      Eigen::Vector3d eye(p.radius * std::cos(az), p.radius * std::sin(az), p.ring_heights[r]);
      Eigen::Vector3d target = p.look_at;
      if (p.jitter_position > 0)
        eye += p.jitter_position * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
      Eigen::Isometry3d T = lookAt(eye, target);
      if (p.jitter_aim_deg > 0) {
        const Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
        T.linear() = T.linear() * Eigen::AngleAxisd(p.jitter_aim_deg * M_PI / 180.0 * axis.norm() / std::sqrt(3.0),
                                                    axis.normalized())
                                      .toRotationMatrix();
      }
      views.push_back(T);
    }
  }
  return views;
}

std::vector<TurntableView> planTurntable(const TurntablePlan& p) {
  if (p.steps < 1 || !(p.radius > 0)) throw std::invalid_argument("turntable plan needs steps >= 1 and a radius");
  const Eigen::Isometry3d T_world_cam = lookAt(Eigen::Vector3d(p.radius, 0, p.height), p.look_at);
  std::vector<TurntableView> views;
  for (int k = 0; k < p.steps; ++k) {
    TurntableView v;
    v.angle = 2 * M_PI * k / p.steps;
    v.T_world_cam = T_world_cam;
    // The plant turned by +angle: in its own frame the camera turned by -angle.
    v.T_plant_cam = Eigen::AngleAxisd(-v.angle, Eigen::Vector3d::UnitZ()) * T_world_cam;
    views.push_back(v);
  }
  return views;
}

}  // namespace plantrec
