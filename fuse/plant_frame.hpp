// The plant frame of a reconstruction: z up, origin on the soil reference under the plant, x
// towards the first camera — so that outputs stand upright in MeshLab, CloudCompare or Blender
// rather than hanging in the first camera's frame (y down, 1 m in front of the origin).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

// How the up direction was found.
enum class UpSource {
  Floor,       // the floor plane the registered views saw, one plane in the world
  KnownPoses,  // the scan's known poses define the world (a rig's frame): kept as it is
  None,        // nothing to go by: the first camera's frame is kept
};
const char* upSourceName(UpSource source);

struct PlantFrame {
  Eigen::Isometry3d T_plant_world = Eigen::Isometry3d::Identity();  // world: the reconstruction's frame
  UpSource up = UpSource::None;
  int floor_views = 0;  // registered views whose floor plane went into the up direction
};

// The floor in the world, up·x + d = 0 (unit up): the mean normal of the registered views' floor
// planes (each n·x + d = 0 in its camera frame, n towards the camera; a turntable's floor,
// perpendicular to its axis, is the same plane in the turning plant's world from every view),
// the offset averaged over the views whose normal agrees with it within 5° (a
// table or a wall taken for the floor does not count). Empty when no view saw a floor.
struct FloorInWorld {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double d = 0;
  int views = 0;  // those averaged
};
std::optional<FloorInWorld> floorFromViews(const std::vector<Eigen::Isometry3d>& T_world_cam, const std::vector<bool>& registered,
                                          const std::vector<std::optional<Eigen::Vector4d>>& floors);

// z: floorFromViews' up; the origin: the floor point under the median horizontal position of the
// fused cloud's lowest 10 cm (the pot or the stem's foot: the soil reference is the floor, not yet
// the pot rim); x: towards the first camera's centre, in the floor plane.
PlantFrame plantFrameFromFloor(const std::vector<Eigen::Isometry3d>& T_world_cam, const std::vector<bool>& registered,
                               const std::vector<std::optional<Eigen::Vector4d>>& floors, const PointCloud& fused);

}  // namespace plantrec
