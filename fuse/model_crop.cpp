#include "fuse/model_crop.hpp"

#include "capture/preprocess.hpp"

namespace plantrec {

ModelCropResult cropModel(const ModelCrop& crop, const Eigen::Isometry3d& T_model_firstcam, PointCloud& cloud,
                          TriangleMesh& mesh) {
  const Eigen::Isometry3d T_box_model =
      crop.frame == CropFrame::FirstView ? T_model_firstcam.inverse() : Eigen::Isometry3d::Identity();
  ModelCropResult r;
  r.applied = true;
  r.points_in = cloud.size(), r.triangles_in = mesh.triangles.size();
  cloud = cropBox(cloud, crop.box, T_box_model);
  mesh = cropBox(mesh, crop.box, T_box_model);
  r.points_kept = cloud.size(), r.triangles_kept = mesh.triangles.size();
  return r;
}

}  // namespace plantrec
