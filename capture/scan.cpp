#include "capture/scan.hpp"
#include "capture/input_error.hpp"

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "capture/image_io.hpp"
#include "capture/scan_readers.hpp"

namespace plantrec {

namespace fs = std::filesystem;

namespace {
// m: a range offset beyond this is a wrong unit or sign, not a calibration (Kinect v2 offsets
// are millimetres; Lachat et al. 2015 measured up to ~1 cm over its range and colours).
constexpr double kMaxRangeOffset = 0.05;
}  // namespace

const char* rigName(Rig rig) {
  switch (rig) {
    case Rig::Orbit: return "orbit";
    case Rig::Turntable: return "turntable";  // camera fixed, plant turning
    case Rig::Handheld: return "handheld";
    case Rig::Unknown: return "unknown";
  }
  return "unknown";
}

Rig rigFromName(const std::string& name) {
  for (Rig r : {Rig::Orbit, Rig::Turntable, Rig::Handheld, Rig::Unknown})
    if (name == rigName(r)) return r;
  throw std::invalid_argument("\"rig\" must be orbit, turntable, handheld or unknown, not \"" + name + "\"");
}

const char* layoutName(ScanLayout layout) {
  switch (layout) {
    case ScanLayout::Native: return "native";
    case ScanLayout::Open3D: return "open3d";
    case ScanLayout::Tum: return "tum";
  }
  return "?";
}

bool Scan::hasColor() const {
  for (const auto& f : frames)
    if (f.color.empty()) return false;
  return !frames.empty();
}
bool Scan::hasKnownPoses() const {
  for (const auto& f : frames)
    if (!f.T_world_cam_known) return false;
  return !frames.empty();
}
bool Scan::hasTruthPoses() const {
  for (const auto& f : frames)
    if (!f.T_world_cam_truth) return false;
  return !frames.empty();
}

Scan openScan(const fs::path& folder, const ScanOpenOptions& options) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw InputError(folder.string() + ": scan folder does not exist");
  if (!fs::is_directory(folder, ec)) throw InputError(folder.string() + ": not a folder");
  Scan scan;
  if (fs::exists(folder / "scan.json")) scan = detail::readNativeScan(folder);
  else if (fs::exists(folder / "depth.txt")) scan = detail::readTumScan(folder, options);
  else if (fs::is_directory(folder / "depth")) scan = detail::readOpen3DScan(folder, options);
  else
    throw InputError(folder.string() +
                             ": not a scan folder (no scan.json, no depth.txt, no depth/ folder)");
  if (scan.frames.empty()) throw InputError(folder.string() + ": scan has no frames");
  if (options.range_offset) scan.range_offset = *options.range_offset;
  if (!(std::abs(scan.range_offset) <= kMaxRangeOffset))
    throw InputError(folder.string() + ": a range offset of " + std::to_string(1000 * scan.range_offset) +
                     " mm is not a calibration (at most " + std::to_string(int(1000 * kMaxRangeOffset)) + " mm either way)");
  return scan;
}

Frame loadFrame(const Scan& scan, size_t i) {
  if (i >= scan.frames.size())
    throw std::out_of_range(scan.root.string() + ": frame " + std::to_string(i) +
                            " does not exist (the scan has " + std::to_string(scan.frames.size()) +
                            " frames)");
  const FrameFiles& ff = scan.frames[i];
  const auto& K = scan.depth_intrinsics;
  Frame f;
  f.index = ff.index;
  f.timestamp = ff.timestamp;
  f.depth_scale = scan.depth_scale;
  f.depth = readDepthImage(ff.depth, cv::Size(K.width, K.height));
  if (!ff.color.empty()) {
    f.color = readColorImage(ff.color);
    const auto& C = scan.color_registered ? K : scan.color_intrinsics;
    if (f.color.cols != C.width || f.color.rows != C.height)
      throw InputError(ff.color.string() + ": colour image is " + std::to_string(f.color.cols) +
                               "x" + std::to_string(f.color.rows) + " but " +
                               (scan.color_registered ? "the depth image is" : "the colour intrinsics say") + " " +
                               std::to_string(C.width) + "x" + std::to_string(C.height) +
                               (f.color.cols == 1920 && f.color.rows == 1080
                                    ? " (1920x1080 is the Kinect v2's raw colour: `plantrec init-scan` writes a scan.json that maps it)"
                                    : ""));
  }
  if (scan.mirrored) {
    cv::flip(f.depth, f.depth, 1);
    if (!f.color.empty()) cv::flip(f.color, f.color, 1);
  }
  f.T_world_cam = ff.T_world_cam_known;
  return f;
}

}  // namespace plantrec
