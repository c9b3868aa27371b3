#include "fuse/plant_frame.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "capture/median.hpp"

namespace plantrec {
namespace {

constexpr double kFloorAgreementDeg = 5;  // as the pose graph's floor consensus (pose_graph.cpp)
constexpr double kBaseBand = 0.10;        // m above the lowest fused point: the pot, the stem's foot
constexpr size_t kMinBasePoints = 50;

struct WorldPlane {
  Eigen::Vector3d n;
  double d;
};

// A camera-frame plane n·x + d = 0 in the world: (R n)·x_w + d − (R n)·t = 0.
WorldPlane toWorld(const Eigen::Isometry3d& T_world_cam, const Eigen::Vector4d& plane) {
  const Eigen::Vector3d n = T_world_cam.linear() * plane.head<3>().normalized();
  return {n, plane[3] / plane.head<3>().norm() - n.dot(T_world_cam.translation())};
}


}  // namespace

const char* upSourceName(UpSource s) {
  switch (s) {
    case UpSource::Floor: return "floor";
    case UpSource::KnownPoses: return "known poses";
    case UpSource::None: return "none";
  }
  return "?";
}

std::optional<FloorInWorld> floorFromViews(const std::vector<Eigen::Isometry3d>& T, const std::vector<bool>& registered,
                                          const std::vector<std::optional<Eigen::Vector4d>>& floors) {
  std::vector<WorldPlane> planes;
  for (size_t i = 0; i < T.size() && i < floors.size(); ++i)
    if (registered[i] && floors[i]) planes.push_back(toWorld(T[i], *floors[i]));
  if (planes.empty()) return std::nullopt;
  FloorInWorld f;
  f.up = Eigen::Vector3d::Zero();
  for (const auto& p : planes) f.up += p.n;
  f.up.normalize();
  f.d = 0;
  for (const auto& p : planes) {
    if (std::acos(std::clamp(p.n.dot(f.up), -1.0, 1.0)) > kFloorAgreementDeg * M_PI / 180) continue;
    f.d += p.d, ++f.views;
  }
  if (f.views == 0) return std::nullopt;
  f.d /= f.views;
  return f;
}

PlantFrame plantFrameFromFloor(const std::vector<Eigen::Isometry3d>& T, const std::vector<bool>& registered,
                               const std::vector<std::optional<Eigen::Vector4d>>& floors, const PointCloud& fused) {
  PlantFrame f;
  const auto floor = floorFromViews(T, registered, floors);
  if (!floor || fused.empty()) return f;
  f.floor_views = floor->views;
  const Eigen::Vector3d up = floor->up;
  const double d = floor->d;
  // The plant's place on the floor: the median, in a floor basis (a, b), of the fused points in
  // the lowest kBaseBand above the floor (the pot or the stem's foot; all points if too few):
  // leaves that reach out to one side do not move it.
  const Eigen::Vector3d a = up.unitOrthogonal(), b = up.cross(a);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& p : fused.points) lowest = std::min(lowest, up.dot(p.cast<double>()) + d);
  std::vector<double> u, v;
  for (const auto& p : fused.points)
    if (up.dot(p.cast<double>()) + d < lowest + kBaseBand) u.push_back(a.dot(p.cast<double>())), v.push_back(b.dot(p.cast<double>()));
  if (u.size() < kMinBasePoints) {
    u.clear(), v.clear();
    for (const auto& p : fused.points) u.push_back(a.dot(p.cast<double>())), v.push_back(b.dot(p.cast<double>()));
  }
  const Eigen::Vector3d centre = upperMedian(u) * a + upperMedian(v) * b;
  const Eigen::Vector3d origin = centre - (up.dot(centre) + d) * up;  // on the floor (n·x + d = 0)
  // x towards the model's first camera, in the floor plane; y = z × x.
  const size_t first = size_t(std::find(registered.begin(), registered.end(), true) - registered.begin());
  const Eigen::Vector3d c0 = T[first < T.size() ? first : 0].translation();
  const Eigen::Vector3d to_cam = (c0 - origin) - (c0 - origin).dot(up) * up;
  const Eigen::Vector3d x = to_cam.norm() > 1e-9 ? Eigen::Vector3d(to_cam.normalized()) : a, y = up.cross(x);
  Eigen::Matrix3d R;
  R.row(0) = x.transpose(), R.row(1) = y.transpose(), R.row(2) = up.transpose();
  f.T_plant_world.linear() = R;
  f.T_plant_world.translation() = -R * origin;
  f.up = UpSource::Floor;
  return f;
}

}  // namespace plantrec
