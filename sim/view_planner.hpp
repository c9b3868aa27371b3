// Where the camera stands: orbit rings around the plant, a fixed camera before a turntable,
// and hand-held jitter. Poses are T_world_cam (camera x right, y down, z forward; world z up).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace plantrec {

// Camera at `eye` looking at `target`, image "up" towards world +z. Throws std::invalid_argument
// when eye == target or the view is exactly vertical.
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

struct OrbitPlan {
  int views_per_ring = 12;
  std::vector<double> ring_heights{0.6, 1.2};  // camera heights above the soil, m
  double radius = 1.4;                         // horizontal distance from the plant axis, m
  Eigen::Vector3d look_at{0, 0, 0.45};
  double start_azimuth_deg = 0;
  double ring_offset_deg = 15;                 // each ring turned by this against the one below
  double jitter_position = 0;                  // hand-held: σ of the camera position, m
  double jitter_aim_deg = 0;                   // σ of the aim, degrees
};
// Views in scanning order: ring by ring, counter-clockwise seen from above.
std::vector<Eigen::Isometry3d> planOrbit(const OrbitPlan& plan, uint64_t seed);

struct TurntablePlan {
  int steps = 24;                 // one turn
  double radius = 1.4, height = 0.8;
  Eigen::Vector3d look_at{0, 0, 0.45};
};
struct TurntableView {
  double angle = 0;               // turntable rotation, radians
  Eigen::Isometry3d T_world_cam;  // the fixed camera in the room
  Eigen::Isometry3d T_plant_cam;  // the camera in the rotated plant's frame (the ground truth)
};
std::vector<TurntableView> planTurntable(const TurntablePlan& plan);

}  // namespace plantrec
