// Leaves that touch, split apart. In a fused model the leaves that leave a whorl together (the
// top of a maize or sugarcane plant) are one connected piece; each leaf is then a branch of that
// piece's skeleton. The skeleton is read off level sets of the geodesic distance from where the
// piece leaves the stem (Verroust & Lazarus 2000, "Extracting skeletal curves from 3D scattered
// data"): the points in a band of that distance form one connected part on a single leaf, and
// several parts where the piece has branched. A branch that goes on beyond its fork for the
// shortest leaf counted (OrganOptions::min_leaf_length) is a leaf of its own; shorter ones (noise,
// a torn edge) stay with the leaf they leave. The part below the forks (shared by several leaves:
// the spindle of rolled young leaves) goes to the leaf nearest along the surface. Two leaves that
// cross (an X: one fork whose arm goes back to the stem) are not split there.
#pragma once

#include <cstddef>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

struct StemLine;

struct LeafSplitOptions {
  double voxel = 0.005;               // m: graph nodes (a blade one node thick), as the midrib's graph
  int reach = 2;                      // voxels: edges bridge up to 17 mm, the leaf clusters' gap
  double band = 0.01;                 // m of geodesic distance per level set (as a midrib's width bins)
};

// The piece's points (z up) split into leaves: lists of indices into `piece`, together all of
// them; one list where it does not branch. A branch shorter than `min_length` (m, beyond its fork)
// or of fewer than `min_points` points is a spur.
std::vector<std::vector<size_t>> splitIntoLeaves(const PointCloud& piece, const StemLine& stem, double min_length,
                                                 size_t min_points, const LeafSplitOptions& options = {});

}  // namespace plantrec
