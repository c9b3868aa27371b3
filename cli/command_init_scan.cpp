// plantrec init-scan DIR: the scan.json for a folder of one's own depth/ and color/ frames.
#include <cstdio>

#include "capture/scan_init.hpp"
#include "cli/commands.hpp"
#include "sim/tof_sensor_model.hpp"

namespace plantrec::cli {
namespace {

struct InitScanArgs {
  std::string folder, sensor = "kinect_v2";
  bool mirrored = false, force = false;
};

void runInitScan(const InitScanArgs& a) {
  ScanInitOptions o;
  if (a.sensor != "kinect_v2") {  // a preset file: its intrinsics, extrinsic and range
    const TofSensorModel m = readSensorPreset(a.sensor);
    o.sensor = m.name, o.depth = m.depth, o.color = m.color, o.T_color_depth = m.T_color_depth;
    o.min_depth = m.min_depth, o.max_depth = m.max_depth;
  }
  o.mirrored = a.mirrored;
  o.overwrite = a.force;
  const ScanInitResult r = initScan(a.folder, o);
  std::printf("wrote %s/scan.json: %zu frames\n", a.folder.c_str(), r.scan.frames.size());
  for (const auto& n : r.notes) std::printf("  %s\n", n.c_str());
  std::printf("next: plantrec info %s, then plantrec reconstruct %s -o OUT\n", a.folder.c_str(), a.folder.c_str());
}

}  // namespace

void addInitScanCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("init-scan", "write the scan.json for a folder of recorded depth/ and color/ frames "
                                              "(Kinect v2 defaults unless --sensor gives a preset)");
  static InitScanArgs a;
  cmd->add_option("DIR", a.folder, "the folder holding depth/ (16-bit PNG or .npy millimetres) and color/ (JPEG or PNG)")
      ->required();
  cmd->add_option("--sensor", a.sensor, "kinect_v2, or a sensor preset JSON (assets/sensors/) with your calibration")
      ->capture_default_str();
  cmd->add_flag("--mirrored", a.mirrored, "the images are stored mirrored left-right (some drivers do)");
  cmd->add_flag("--force", a.force, "replace an existing scan.json");
  cmd->callback([] { runInitScan(a); });
}

}  // namespace plantrec::cli
