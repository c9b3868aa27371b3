// The views of a scan made ready for registration and fusion: frames loaded and preprocessed,
// the static background of a turntable removed (and, once registered, the pot and stalk base
// about its axis brought back), then the registered views fused into mesh and cloud.
// Internal to fuse/ (reconstruction.cpp; the capture benchmark measures its stages too).
#pragma once

#include <optional>
#include <vector>

#include "capture/frame.hpp"
#include "capture/point_cloud.hpp"
#include "fuse/plant_isolation.hpp"
#include "fuse/reconstruction.hpp"
#include "register/registration.hpp"
#include "capture/stage_clock.hpp"

namespace plantrec::detail {

struct PreparedView {
  Frame frame;            // depth masked to what preprocessing kept (the plant)
  PointCloud cloud;       // camera frame, with normals
  std::optional<Eigen::Vector3d> up;
  std::optional<Eigen::Vector4d> floor;  // the floor plane in the camera frame
  std::optional<Eigen::Vector3d> axis_point;  // orbits: where the plant stands (capture/plant_axis.hpp)
  cv::Mat raw_depth;      // as recorded, for the free-space test
  cv::Mat with_static;    // turntable: kept depth before the static background went
  PointCloud surroundings;  // camera frame, with normals: the plant with what stood near it (orbits; empty: nothing did)
  // m: the recorded frame's depth noise (capture/depth_smoothing.hpp, frameDepthNoise; empty: too
  // few flat windows), as preprocessing measured it (turntables: in their first pass, on the
  // whole frame).
  std::optional<double> noise;
  // ReconstructionOptions::floor_in_model: the view preprocessed with its floor, for fusion once
  // registered (putFloorsBack).
  PointCloud with_floor;
};

// What a view is registered on: its surroundings where preprocessing kept them, else its cloud.
inline const PointCloud& registrationCloud(const PreparedView& v) { return v.surroundings.empty() ? v.cloud : v.surroundings; }

// What registerPair knows of two prepared views besides their clouds: the ups, the plant's axis
// points, the target's depth as recorded (the free-space test).
RegistrationInputs pairInputs(const Scan& scan, const PreparedView& source, const PreparedView& target);

struct PreparedScan {
  std::vector<PreparedView> views;
  bool turntable = false;
};

// Frames, preprocessing, static background (turntable scans).
PreparedScan prepareViews(const Scan& scan, const ReconstructionOptions& o, Reconstruction& rec);

// Turntable scans lose, with the static background, what is round about the turntable axis
// (pot, stalk base): it looks the same in every frame. Once the views are registered, the axis
// is the normal through the centre of the circle of camera centres (axisFromCameraCentres);
// static pixels within `axis_radius` of it and above the turntable's top come back for the fusion.
void restoreAxisPixels(const Scan& scan, PreparedScan& ps, const std::vector<Eigen::Isometry3d>& T_world_cam,
                       const std::vector<bool>& registered, const ReconstructionOptions& o, Reconstruction& rec);

// ReconstructionOptions::floor_in_model, once registered: each view's cloud and masked depth are
// those of its preprocessing with the floor (PreparedView::with_floor).
void putFloorsBack(const Scan& scan, PreparedScan& ps);

// The registered views with only what the world-space isolation (fuse/plant_isolation.hpp) keeps
// of their clouds and masked depth, when the floor is known and preprocessing isolated the plant
// (ReconstructionOptions::preprocessing.isolate_plant); else the views as they are. Images are
// shared with `views`, not copied. `summary` (optional) receives what was kept.
std::vector<PreparedView> isolatedViews(const Scan& scan, const std::vector<PreparedView>& views,
                                        const std::vector<Eigen::Isometry3d>& T_world_cam, const std::vector<bool>& registered,
                                        const ReconstructionOptions& o, PlantIsolationResult* summary = nullptr);

// TSDF mesh and merged cloud of the registered views.
void fuseViews(const Scan& scan, const std::vector<PreparedView>& views, const ReconstructionOptions& o, Reconstruction& rec,
               StageClock& clock);

}  // namespace plantrec::detail
