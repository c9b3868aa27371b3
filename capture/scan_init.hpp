// `plantrec init-scan`: the scan.json for a folder of frames a user recorded (depth/ as 16-bit
// PNG or NumPy .npy millimetres, color/ as JPEG/PNG, raw 1920x1080 or registered to depth), with
// a sensor's default intrinsics and depth-to-colour extrinsic (Kinect v2 unless told otherwise).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "capture/scan.hpp"

namespace plantrec {

struct ScanInitOptions {
  std::string sensor = "kinect_v2";
  CameraIntrinsics depth = kinectV2DepthIntrinsics();
  CameraIntrinsics color = kinectV2ColorIntrinsics();
  Eigen::Isometry3d T_color_depth = kinectV2T_color_depth();
  double min_depth = 0.5, max_depth = 4.5;  // m: the sensor's range (libfreenect2 defaults)
  bool mirrored = false;                    // the images are stored mirrored (some drivers)
  bool overwrite = false;                   // replace an existing scan.json
};

struct ScanInitResult {
  Scan scan;                          // as written and read back
  std::vector<std::string> notes;     // what was assumed, for the user
};

// Writes FOLDER/scan.json. Frames are paired by their order in name (any zero-padding).
// Throws std::runtime_error naming the folder or file: no depth/, no frames, colour and depth
// counts differ, frame sizes that fit neither the sensor nor each other, an existing scan.json
// (unless `overwrite`).
ScanInitResult initScan(const std::filesystem::path& folder, const ScanInitOptions& options);

}  // namespace plantrec
