// What stands around the plant in a simulated room: floor, walls, a table, clutter boxes, a
// greenhouse (concrete floor, knee walls under glass, poles, a bench, a person), and the
// turntable disc.
#pragma once

#include <cstdint>
#include <string>

#include "capture/surface_model.hpp"

namespace plantrec {

enum class Surroundings { None, Floor, Room, Clutter, Greenhouse };
// "none", "floor", "room", "clutter", "greenhouse"; throws std::invalid_argument for anything else.
Surroundings surroundingsFromName(const std::string& name);

// Static geometry in the world frame, the floor at z = floor_z. Clutter is seeded.
SurfaceModel makeSurroundings(Surroundings kind, double floor_z, uint64_t seed);

// An axis-aligned box from `lo` to `hi` (outward normals).
TriangleMesh makeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
// A horizontal disc platter (turntable), top at z_top.
TriangleMesh makeTurntableDisc(double radius, double z_top, double thickness);

}  // namespace plantrec
