// A triangle mesh made of named parts (stalk, leaf_03, pot ...), each with a material: what a
// glTF file holds, reduced to what plantrec renders and measures.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "capture/triangle_mesh.hpp"

namespace plantrec {

struct SurfaceMaterial {
  Eigen::Vector3f base_color{0.8f, 0.8f, 0.8f};  // linear RGB in [0, 1]
  float ir_reflectivity = 0.5f;  // at the Kinect's 850 nm; stored in the glTF material's extras
};

struct SurfaceModel {
  TriangleMesh mesh;                     // mesh.object_ids[t] = part index of triangle t
  std::vector<std::string> part_names;   // by part index
  std::vector<SurfaceMaterial> materials;  // by part index

  // Appends `part` as a new part with its own name and material; returns its index.
  int addPart(const std::string& name, TriangleMesh part, const SurfaceMaterial& material);
  // Area of the triangles of the parts whose name starts with `prefix`.
  double partArea(const std::string& prefix) const;
};

// .glb / .gltf (tinygltf: node transforms, several meshes and primitives, base-colour factors;
// base-colour textures are sampled at the vertices into vertex colours), .ply and .obj.
// Throws std::runtime_error naming the file when it is missing, corrupt or has no triangles.
SurfaceModel loadSurfaceModel(const std::filesystem::path& path);

// A mesh from another tool in its own units and up axis: `up` names the file's axis that points
// up ("x", "y", "z", "-x", "-y", "-z"), `units` its length unit ("m", "cm", "mm"). Returns the
// similarity that maps it into plantrec's metres with +Z up (a rotation, then the scale).
// Throws std::invalid_argument naming the value for anything else.
Eigen::Affine3d toMetresZUp(const std::string& up, const std::string& units);
// Applies it to the mesh's vertices (and normals).
void transformModel(SurfaceModel& model, const Eigen::Affine3d& T);

// Binary glTF 2.0: one node and mesh per part, positions, normals, optional vertex colours
// (COLOR_0), one material per part (double-sided, base colour, extras.ir_reflectivity).
void writeGlb(const std::filesystem::path& path, const SurfaceModel& model);

}  // namespace plantrec
