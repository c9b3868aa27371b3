// The paper's crop box on the fused model, for what the plant isolation misses (a bench the
// plant stands on, a neighbour's leaves): only the cloud points and the mesh triangles wholly
// inside it are kept.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "capture/point_cloud.hpp"
#include "capture/triangle_mesh.hpp"

namespace plantrec {

// Which frame the box is in: the model's (the plant frame, z up from the floor, when the floor
// gave up; else the model's first camera), or the model's first camera (x right, y down, z
// forward: what that view showed).
enum class CropFrame { Model, FirstView };

struct ModelCrop {
  Eigen::AlignedBox3f box;
  CropFrame frame = CropFrame::Model;
};

struct ModelCropResult {
  bool applied = false;
  size_t points_in = 0, points_kept = 0, triangles_in = 0, triangles_kept = 0;
};

// `T_model_firstcam`: the first view's camera in the model frame (for CropFrame::FirstView).
ModelCropResult cropModel(const ModelCrop& crop, const Eigen::Isometry3d& T_model_firstcam, PointCloud& cloud,
                          TriangleMesh& mesh);

}  // namespace plantrec
