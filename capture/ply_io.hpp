// PLY files that CloudCompare, MeshLab and Blender open: binary little-endian, vertex
// properties x y z, nx ny nz, red green blue; faces as uchar-counted int lists.
#pragma once

#include <filesystem>
#include <string>

#include "capture/point_cloud.hpp"
#include "capture/triangle_mesh.hpp"

namespace plantrec {

// `frame` names the coordinate frame in a header comment ("frame: ..."), beside "units: metres".
void writePlyCloud(const std::filesystem::path& path, const PointCloud& cloud, const std::string& frame = "");
void writePlyMesh(const std::filesystem::path& path, const TriangleMesh& mesh, const std::string& frame = "");

// Reads ASCII or binary (little/big endian) PLY: vertex x y z (float or double), optional
// normals (nx.. or normal_x..), colours (red green blue), faces (vertex_indices/vertex_index).
// Throws std::runtime_error naming the file when it is missing, truncated or malformed.
PointCloud readPlyCloud(const std::filesystem::path& path);
TriangleMesh readPlyMesh(const std::filesystem::path& path);

}  // namespace plantrec
