#include "capture/scan_init.hpp"
#include "capture/input_error.hpp"

#include <algorithm>
#include <stdexcept>

#include "capture/image_io.hpp"
#include "capture/scan_readers.hpp"

namespace plantrec {

namespace fs = std::filesystem;

namespace {

std::string size(const cv::Size& s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

// Registered (depth resolution) or the sensor's raw colour; anything else is refused.
bool colourIsRegistered(const fs::path& first, const ScanInitOptions& o) {
  const cv::Size c = readColorImage(first).size(), d(o.depth.width, o.depth.height), raw(o.color.width, o.color.height);
  if (c == d) return true;
  if (c == raw) return false;
  throw InputError(first.string() + ": colour is " + size(c) + ", neither the depth size " + size(d) +
                           " (registered colour) nor the sensor's raw colour " + size(raw));
}

}  // namespace

ScanInitResult initScan(const fs::path& folder, const ScanInitOptions& o) {
  if (!fs::is_directory(folder)) throw InputError(folder.string() + ": not a folder");
  if (fs::exists(folder / "scan.json") && !o.overwrite)
    throw InputError((folder / "scan.json").string() + ": exists; --force replaces it");
  const auto depth = detail::filesWithExtensions(folder / "depth", detail::kDepthFrameExtensions);
  const auto color = detail::filesWithExtensions(folder / "color", detail::kColorFrameExtensions);
  if (depth.empty()) throw InputError((folder / "depth").string() + ": no depth frames (16-bit PNG or .npy millimetres)");
  if (!color.empty() && color.size() != depth.size())
    throw InputError(folder.string() + ": " + std::to_string(color.size()) + " colour frames but " +
                             std::to_string(depth.size()) + " depth frames (they are paired by name order)");
  const cv::Size d = readDepthImage(depth.front()).size();
  if (d != cv::Size(o.depth.width, o.depth.height))
    throw InputError(depth.front().string() + ": depth is " + size(d) + " but the " + o.sensor + " sensor's is " +
                             size(cv::Size(o.depth.width, o.depth.height)) + ": give --sensor with your camera's intrinsics");
  ScanInitResult r;
  Scan& s = r.scan;
  s.root = folder;
  s.sensor = o.sensor;
  s.depth_intrinsics = o.depth;
  s.min_depth = o.min_depth, s.max_depth = o.max_depth;
  s.mirrored = o.mirrored;
  s.color_registered = color.empty() || colourIsRegistered(color.front(), o);
  s.color_intrinsics = s.color_registered ? o.depth : o.color;
  s.T_depth_color = s.color_registered ? Eigen::Isometry3d::Identity() : o.T_color_depth.inverse();
  for (size_t i = 0; i < depth.size(); ++i) {
    FrameFiles f;
    f.index = int(i);
    f.depth = depth[i];
    if (!color.empty()) f.color = color[i];
    s.frames.push_back(f);
  }
  writeScanJson(s);
  r.notes.push_back("intrinsics and depth-to-colour extrinsic: the " + o.sensor +
                    " defaults, not a calibration of your camera (put yours in scan.json: \"depth\", \"color\", "
                    "\"T_depth_color\"; docs/scan-format.md)");
  r.notes.push_back(color.empty() ? "no colour frames: the model will have no colour"
                                  : s.color_registered ? "colour registered to the depth image (same size)"
                                                       : "colour is the sensor's raw " + size(cv::Size(o.color.width, o.color.height)) +
                                                             ": mapped to depth with the extrinsic");
  r.notes.push_back(std::string("images ") + (o.mirrored ? "stored mirrored (un-mirrored on reading)" : "not mirrored") +
                    "; depth range " + std::to_string(o.min_depth).substr(0, 4) + "-" + std::to_string(o.max_depth).substr(0, 4) + " m");
  r.scan = openScan(folder);
  return r;
}

}  // namespace plantrec
