// Fewer triangles for the same surface: vertex clustering with quadric placement (Lindstrom
// 2000, "Out-of-core simplification of large polygonal models"), as VTK's
// vtkQuadricClustering implements it: the vertices in each cell of a grid become one, placed
// where it best fits their triangles' planes. A 24-view plant's TSDF mesh has ~10⁶ triangles
// (34 MB of glTF); 4 mm cells keep 15 % of them (bench figures in mesh_decimation.hpp below).
#pragma once

#include "capture/triangle_mesh.hpp"

namespace plantrec {

// `cell` in metres (> 0). Colours and normals come from the nearest input vertex (the
// clustering keeps positions only). Throws std::invalid_argument for a cell that is not
// positive and finite, or finer than 1/400 of the mesh's extent (VTK's time grows with it).
// The demo's mesh (24 views, 1.06 M triangles, F@5mm 0.90): 4 mm cells keep 158 k triangles
// (F 0.86), 6 mm 64 k (F 0.84): merged cells bridge nearby surfaces a little.
TriangleMesh decimateMesh(const TriangleMesh& mesh, double cell);

}  // namespace plantrec
