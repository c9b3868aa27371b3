// Per-view preprocessing, each stage one function (the paper's background removal and
// statistical outlier removal, plus flying pixels, voxels, normals and plant segmentation).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "capture/point_cloud.hpp"

namespace plantrec {

// The paper's "3-D coordinate value range": keeps points inside the box (in the cloud's frame,
// or in the frame T_box_cloud maps into).
PointCloud cropBox(const PointCloud& cloud, const Eigen::AlignedBox3f& box,
                   const Eigen::Isometry3d& T_box_cloud = Eigen::Isometry3d::Identity());
// ... and of a mesh the triangles wholly inside, with the vertices they use.
struct TriangleMesh;
TriangleMesh cropBox(const TriangleMesh& mesh, const Eigen::AlignedBox3f& box,
                     const Eigen::Isometry3d& T_box_mesh = Eigen::Isometry3d::Identity());

struct FlyingPixelOptions {
  double max_jump = 0.02;       // metres: a neighbour nearer and one farther by this much ...
  double relative_jump = 0.01;  // ... or this fraction of the pixel's depth, whichever is larger
};
// Mixed (flying) pixels on the depth image: zeroes pixels that lie between two surfaces, with
// a valid 3x3 neighbour nearer and another farther by more than the threshold. (Zeroing every
// pixel with a jump to one side, like libfreenect2's edge filter, takes thin leaves whole and,
// in daylight noise, tears the plant apart.) Returns the filtered copy.
cv::Mat removeFlyingPixels(const cv::Mat& depth, double depth_scale, const FlyingPixelOptions& opt = {});

// Static background of a fixed camera (turntable rigs): where at least half the frames (and
// at least two) measure the same depth (within `tolerance` of the median), that depth is the
// static scene and is zeroed in every frame that sees it (the
// room, and the pot and turntable, which look the same at every angle). Frames must share size.
// Only what moves between frames stays. Returns the share of valid pixels that were static.
double removeStaticBackground(std::vector<cv::Mat>& depths, double depth_scale, double tolerance = 0.01);

// Statistical outlier removal (PCL): mean distance d_i to the k nearest neighbours; keep
// points with d_i within mu + alpha * sigma (the paper: k = 50, alpha = 1).
PointCloud removeStatisticalOutliers(const PointCloud& cloud, int k = 50, double alpha = 1.0);

// One point per occupied voxel: the centroid, with averaged colour and normal. Deterministic.
PointCloud voxelDownsample(const PointCloud& cloud, double voxel_size);

// Normals by PCA over the neighbours within `radius` (PCL, OpenMP), oriented towards
// `viewpoint` (the camera centre in the cloud's frame). Points with too few neighbours get
// the direction to the viewpoint. Sets cloud.normals.
void estimateNormals(PointCloud& cloud, double radius, const Eigen::Vector3f& viewpoint);

struct PlaneRemovalResult {
  PointCloud remaining;
  std::optional<Eigen::Vector4f> plane;  // a x + b y + c z + d = 0, when one was removed
  size_t removed = 0;
  double residual_sigma = 0;             // m: robust σ of the points within 5 cm of the plane (the view's noise there)
};
// Removes the dominant plane (floor, table) found by RANSAC (fixed seed) when it holds at least
// `min_share` of the points: every point behind it (seen from the camera) and within a band in
// front of it of max(distance, 3 σ) — σ the robust spread of the points near it at that range
// (0.25 m bins), so that the speckled floor of a daylight frame, noisier the farther it is
// (σ 5–15 mm), goes as a whole, not as a cloud of outliers. A plane that points are seen
// through (behind its band, in the directions its own points fill: no support but a cut through
// an object, when no floor is in view) removes nothing and comes back empty.
PlaneRemovalResult removeDominantPlane(const PointCloud& cloud, double distance = 0.01,
                                       double min_share = 0.1, int iterations = 1000);

// Clusters as connected components of occupied voxels of edge `tolerance`/2 (26-neighbourhood,
// union-find): points up to `tolerance`/2 apart always join, points more than √3·`tolerance`
// apart never do. Each a sorted list of indices; clusters under `min_points` are left out.
std::vector<std::vector<size_t>> voxelClusters(const PointCloud& cloud, double tolerance, int min_points);

// The object the camera is aimed at: of the Euclidean clusters (gap `tolerance`, 50 points or
// more) that the optical axis passes within 10° of, the nearest (median depth) that is not a
// fragment (a tenth of the largest of them): the plant before a person or pole behind it. With
// it go, transitively, the clusters whose bounding boxes come within `merge_gap` of what is
// kept (leaves cut off by a thin stalk, speckle or occlusion).
PointCloud keepAimedCluster(const PointCloud& cloud, double tolerance, double merge_gap = 0.15);

// Euclidean clustering with `tolerance`; keeps the cluster (of at least min_points) whose
// centroid is nearest to `centre` (default: the median point of the cloud).
PointCloud keepCentralCluster(const PointCloud& cloud, double tolerance,
                              std::optional<Eigen::Vector3f> centre = std::nullopt, int min_points = 50);

}  // namespace plantrec
