// Mesh builders for plant organs: tubes (stalk, sheath, pot) and folded ribbons (leaf blades).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "capture/triangle_mesh.hpp"

namespace plantrec {

// A generalised cylinder: a ring of `sides` vertices at every axis point, radius[i] there,
// frames carried along by parallel transport (no twist). A zero radius closes the tube.
TriangleMesh tubeAlong(const std::vector<Eigen::Vector3d>& axis, const std::vector<double>& radius, int sides);

// One cross-section of a leaf blade.
struct BladeSection {
  Eigen::Vector3d centre;  // on the midrib
  Eigen::Vector3d across;  // unit, in the blade, perpendicular to the midrib
  Eigen::Vector3d normal;  // unit, the blade's upper side
  double width = 0;        // unfolded width
};
// A ribbon through the sections; each half of the cross-section is a straight segment of
// length width/2 tilted by `fold` (radians) out of the plane towards the normal: a V-fold
// along the midrib that keeps the surface width (so the area stays ∫ width ds).
TriangleMesh foldedBlade(const std::vector<BladeSection>& sections, int across_segments, double fold);

// A leaf blade: the midrib leaves `base` towards `azimuth` at elevation `elevation0` and bends
// down to elevation0 − (elevation0 + droop)·x² at fraction x of its length, drifting in
// azimuth by drift·x and twisting by twist·x; its width is width · width_profile(x, widest).
struct LeafShape {
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  double azimuth = 0, elevation0 = 0, droop = 0, drift = 0, twist = 0;
  double length = 0, width = 0, widest = 0.5, fold = 0;
  double (*width_profile)(double x, double widest) = nullptr;
};
Eigen::Vector3d leafDirection(const LeafShape& leaf, double x);
TriangleMesh makeBlade(const LeafShape& leaf, int sections, int across_segments);
// One side's area, ∫ width ds along the midrib.
double bladeArea(const LeafShape& leaf);

// An angle in radians as degrees in [0, 360).
double azimuthDeg(double radians);

// Integrated area of a width profile sampled at arc lengths s (trapezoid rule).
double ribbonArea(const std::vector<double>& s, const std::vector<double>& width);

}  // namespace plantrec
