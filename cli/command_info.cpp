// plantrec info SCAN: what a scan folder holds.
#include <cstdio>
#include <iostream>
#include <limits>

#include "capture/scan.hpp"
#include "cli/commands.hpp"

namespace plantrec::cli {
namespace {

std::string describe(const CameraIntrinsics& K) {
  char buf[256];
  const auto& d = K.distortion;
  std::snprintf(buf, sizeof buf, "%dx%d  fx %.3f  fy %.3f  cx %.3f  cy %.3f  distortion ", K.width, K.height, K.fx,
                K.fy, K.cx, K.cy);
  std::string s = buf;
  if (d.isZero()) return s + "none";
  std::snprintf(buf, sizeof buf, "k1 %.4f k2 %.4f p1 %.4f p2 %.4f k3 %.4f", d.k1, d.k2, d.p1, d.p2, d.k3);
  return s + buf;
}

void runInfo(const ScanArgument& arg) {
  const std::string& folder = arg.folder;
  const Scan scan = arg.open();
  std::printf("scan         %s\n", folder.c_str());
  std::printf("layout       %s\n", layoutName(scan.layout));
  const bool native = scan.layout == ScanLayout::Native;
  std::printf("sensor       %s%s%s\n", scan.sensor.c_str(), native ? "" : " (this layout does not record it)",
              scan.mirrored ? " (images stored mirrored)" : "");
  std::printf("frames       %zu\n", scan.frames.size());
  std::printf("depth        %s\n", describe(scan.depth_intrinsics).c_str());
  if (native)
    std::printf("depth scale  %g units per metre, sensor range %.2f-%.2f m\n", scan.depth_scale, scan.min_depth, scan.max_depth);
  else
    std::printf("depth scale  %g units per metre; sensor range not recorded by this layout (all depths read)\n", scan.depth_scale);
  if (scan.range_offset != 0) std::printf("range offset %+.1f mm along each ray (the camera's calibration)\n", 1000 * scan.range_offset);
  else std::printf("range offset none (a calibrated one goes in scan.json depth.range_offset or --range-offset)\n");
  if (!scan.hasColor()) std::printf("colour       none\n");
  else if (scan.color_registered) std::printf("colour       registered to the depth image\n");
  else {
    const auto t = scan.T_depth_color.translation() * 1000.0;
    std::printf("colour       %s\n             T_depth_color translation (%.1f, %.1f, %.1f) mm\n",
                describe(scan.color_intrinsics).c_str(), t.x(), t.y(), t.z());
  }
  double zmin = std::numeric_limits<double>::infinity(), zmax = 0;
  size_t valid = 0, total = 0;
  for (size_t i = 0; i < scan.frames.size(); ++i) {
    const Frame f = loadFrame(scan, i);
    for (int v = 0; v < f.depth.rows; ++v)
      for (int u = 0; u < f.depth.cols; ++u) {
        const uint16_t d = f.depth.at<uint16_t>(v, u);
        ++total;
        if (d == 0) continue;
        ++valid;
        zmin = std::min(zmin, d / f.depth_scale);
        zmax = std::max(zmax, d / f.depth_scale);
      }
  }
  if (valid) std::printf("depth range  %.3f-%.3f m measured\n", zmin, zmax);
  else std::printf("depth range  no valid depth in any frame\n");
  std::printf("valid pixels %.1f %%\n", total ? 100.0 * double(valid) / double(total) : 0.0);
  std::printf("known poses  %s\n", scan.hasKnownPoses() ? "yes (poses.txt)" : "no");
  size_t truth = 0;
  for (const auto& f : scan.frames) truth += f.T_world_cam_truth.has_value();
  std::printf("ground truth %s\n", truth ? (std::to_string(truth) + " poses" +
                                            (scan.groundtruth_dir.empty() ? "" : ", " + scan.groundtruth_dir.string()))
                                               .c_str()
                                         : "no");
}

}  // namespace

void addInfoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("info", "describe a scan folder (layout, frames, intrinsics, depth, poses)");
  static ScanArgument scan;
  scan.addTo(cmd);
  cmd->callback([] { runInfo(scan); });
}

}  // namespace plantrec::cli
