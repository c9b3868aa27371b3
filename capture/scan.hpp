// A scan folder: the frames of one plant from several sides, in one of three layouts
// (native `scan.json`, Open3D/Redwood, TUM RGB-D; see docs/scan-format.md).
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "capture/camera.hpp"
#include "capture/frame.hpp"

namespace plantrec {

enum class ScanLayout { Native, Open3D, Tum };
const char* layoutName(ScanLayout layout);

// How the views were taken: scan.json "rig" ("orbit", "turntable", "handheld", "unknown").
enum class Rig { Unknown, Orbit, Turntable, Handheld };
const char* rigName(Rig rig);
// Throws std::invalid_argument naming the known rigs.
Rig rigFromName(const std::string& name);

struct FrameFiles {
  int index = 0;
  double timestamp = 0;
  std::filesystem::path depth;  // absolute or relative to the working directory
  std::filesystem::path color;  // empty when the frame has no colour
  std::optional<Eigen::Isometry3d> T_world_cam_known;  // poses.txt: usable by the pipeline
  std::optional<Eigen::Isometry3d> T_world_cam_truth;  // ground truth: only for evaluation
};

struct Scan {
  std::filesystem::path root;
  ScanLayout layout = ScanLayout::Native;
  std::string sensor = "unknown";
  CameraIntrinsics depth_intrinsics;
  // Colour intrinsics; when `color_registered`, colour is at depth resolution and aligned
  // pixel for pixel with depth (then these equal the depth intrinsics).
  CameraIntrinsics color_intrinsics;
  bool color_registered = true;
  Eigen::Isometry3d T_depth_color = Eigen::Isometry3d::Identity();  // colour -> depth frame
  double depth_scale = 1000;             // depth units per metre
  double min_depth = 0.0, max_depth = 10.0;  // valid measurement range, metres
  // m added along each pixel's ray to what it reads: the depth camera's calibrated range offset
  // (scan.json depth.range_offset; 0: none). ToF cameras read dark and oblique returns farther
  // (Lachat et al. 2015): a Kinect v2 in daylight reads a plant 2–3 mm too far, which no fit
  // between views can see — each camera absorbs it as a shift along its optical axis
  // (docs/sensor-model.md, "Range offset"). Every use of depth as geometry applies it.
  double range_offset = 0;
  bool mirrored = false;  // images stored mirrored (left-right); the reader un-mirrors them
  Rig rig = Rig::Unknown;  // scan.json "rig"
  std::vector<FrameFiles> frames;
  std::filesystem::path groundtruth_dir;  // native layout: groundtruth/ if present

  bool hasColor() const;
  bool hasKnownPoses() const;
  bool hasTruthPoses() const;
};

struct ScanOpenOptions {
  // TUM folders carry no intrinsics: give them here, or as camera_intrinsic.json beside rgb.txt;
  // an Open3D-layout folder without camera_intrinsic.json takes them from here too.
  std::optional<CameraIntrinsics> intrinsics;
  double tum_max_time_difference = 0.02;  // s, colour/depth/ground-truth association
  std::optional<double> range_offset;     // m: replaces the folder's Scan::range_offset
};

// Detects the layout and reads the folder's metadata (not the images). Throws
// std::runtime_error naming the file and the problem when anything is missing or malformed.
Scan openScan(const std::filesystem::path& folder, const ScanOpenOptions& options = {});

// Reads and checks frame i (depth size against intrinsics, colour size, bit depths).
Frame loadFrame(const Scan& scan, size_t i);

// Writes scan.json for `scan` (frames must point into scan.root); images are written by the
// caller (see ScanWriter) so that frames can be streamed.
void writeScanJson(const Scan& scan);

// Streams a native scan folder: depth/NNNNNN.png, color/NNNNNN.(jpg|png), scan.json on finish.
class ScanWriter {
 public:
  ScanWriter(std::filesystem::path root, Scan metadata, std::string color_extension = ".jpg");
  // Writes the frame's images and records it; `frame.T_world_cam` goes to poses.txt if set.
  void add(const Frame& frame);
  // Writes scan.json (and poses.txt when every frame had a pose). Returns the scan as read back.
  Scan finish();

 private:
  std::filesystem::path root_;
  Scan scan_;
  std::string color_ext_;
};

}  // namespace plantrec
