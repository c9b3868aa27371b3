// A truncated signed distance volume on a sparse voxel hash (blocks of 4³ voxels allocated
// where depth is seen), integrated frame by frame — the running weighted average of Curless &
// Levoy 1996 ("A volumetric method for building complex models from range images") over the
// projective distance along the ray, as KinectFusion (Newcombe et al. 2011) — and meshed by
// marching tetrahedra (Doi & Koide 1991; tsdf_mesh.cpp).
// Two-sided: each voxel keeps two TSDFs, one for the views on the side it was first seen from
// and one for the opposite side, so that a leaf thinner than a voxel, seen from both sides,
// is not averaged away (the two sides' signed distances would cancel in one TSDF).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>

#include "capture/camera.hpp"
#include "capture/triangle_mesh.hpp"

namespace plantrec {

struct TsdfOptions {
  double voxel = 0.003;       // m
  double truncation = 0.012;  // m
  double max_depth = 2.5;     // m: farther measurements are not integrated
  bool two_sided = true;
};

// How many views saw the surface: voxels within half a voxel of a zero crossing, per side,
// counted by the views that saw them near the surface.
struct SurfaceCoverage {
  size_t seen_once = 0, seen_more = 0;
  double seenOnceShare() const { return seen_once + seen_more ? double(seen_once) / double(seen_once + seen_more) : 0.0; }
};

class TsdfVolume {
 public:
  // Throws std::invalid_argument for an impossible voxel, truncation or depth limit.
  explicit TsdfVolume(const TsdfOptions& options);
  ~TsdfVolume();
  TsdfVolume(TsdfVolume&&) noexcept;
  // depth CV_16UC1 (depth_scale units per metre); colour CV_8UC3 BGR registered to the depth
  // pixels, or empty. Weight 1/z²: near measurements count more. `range_offset`: the camera's
  // (Scan::range_offset), m along each ray.
  void integrate(const cv::Mat& depth, double depth_scale, const CameraIntrinsics& K, const Eigen::Isometry3d& T_world_cam,
                 const cv::Mat& color = cv::Mat(), double range_offset = 0);
  // Zero crossings of both sides' TSDFs where every corner was seen near the surface (within
  // the truncation) by at least `min_views` frames.
  TriangleMesh extractMesh(int min_views = 1) const;
  SurfaceCoverage surfaceCoverage() const;
  size_t blockCount() const;
  struct Impl;  // the blocks and their index (fuse/tsdf_blocks.hpp, internal to fuse/)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace plantrec
