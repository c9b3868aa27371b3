// The native layout: scan.json + depth/ + color/ (+ poses.txt, groundtruth/).
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "capture/input_error.hpp"
#include "capture/atomic_file.hpp"
#include "capture/image_io.hpp"
#include "capture/intrinsics_json.hpp"
#include "capture/scan_readers.hpp"
#include "capture/trajectory.hpp"

namespace plantrec {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "plantrec-scan";
constexpr int kVersion = 1;

std::vector<double> matrixRowMajor(const Eigen::Isometry3d& T) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(T.matrix()(r, c));
  return v;
}

std::string frameName(int index, const std::string& ext) {
  std::ostringstream ss;
  ss << std::setw(6) << std::setfill('0') << index << ext;
  return ss.str();
}

}  // namespace

nlohmann::json detail::readJsonFile(const fs::path& file) {
  const std::string text = readFileBytes(file);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // parse errors, and out_of_range for numbers like 1e309
    throw InputError(file.string() + ": malformed JSON: " + e.what());
  }
}

namespace {
constexpr const char* kKeysHint = " (docs/scan-format.md lists the keys; `plantrec init-scan DIR` writes a complete scan.json)";

const json& required(const json& j, const char* key, const char* what) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument(std::string("missing \"") + key + "\", " + what + kKeysHint);
  return j.at(key);
}
}  // namespace

Scan detail::readNativeScan(const fs::path& folder) {
  const fs::path file = folder / "scan.json";
  const json j = readJsonFile(file);
  Scan s;
  s.root = folder;
  s.layout = ScanLayout::Native;
  try {
    if (j.value("format", std::string()) != kFormat)
      throw std::invalid_argument(std::string("\"format\" must be \"") + kFormat + "\"");
    s.sensor = j.value("sensor", std::string("unknown"));
    s.mirrored = j.value("mirrored", false);
    s.rig = rigFromName(j.value("rig", std::string("unknown")));
    const json& d = required(j, "depth", "the depth camera (fx, fy, cx, cy, width, height, scale)");
    updateIntrinsicsFromJson(d, s.depth_intrinsics);
    s.depth_scale = d.value("scale", 1000.0);
    s.min_depth = d.value("min_depth", 0.0);
    s.max_depth = d.value("max_depth", 10.0);
    s.range_offset = d.value("range_offset", 0.0);
    if (!(s.depth_scale > 0) || !std::isfinite(s.depth_scale) || s.depth_scale > 1e6)
      throw std::invalid_argument("depth scale must be a positive number of units per metre (at most 1e6)");
    if (!(s.min_depth >= 0) || !(s.max_depth > s.min_depth) || !(s.max_depth <= 100))
      throw std::invalid_argument("need 0 <= min_depth < max_depth <= 100 m");
    s.depth_intrinsics.validate("depth intrinsics");
    if (j.contains("color")) {
      const json& c = j.at("color");
      s.color_registered = c.value("registered", false);
      s.color_intrinsics = s.color_registered ? s.depth_intrinsics : CameraIntrinsics{};
      if (!s.color_registered) updateIntrinsicsFromJson(c, s.color_intrinsics);
      s.color_intrinsics.validate("color intrinsics");
    }
    if (j.contains("T_depth_color")) {
      const auto v = j.at("T_depth_color").get<std::vector<double>>();
      if (v.size() != 16) throw std::invalid_argument("T_depth_color must have 16 values (row-major 4x4)");
      Eigen::Matrix4d M;
      for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[i];
      s.T_depth_color = rigidFromMatrix(M, "T_depth_color");
    }
    for (const json& fj : required(j, "frames", "the list of frames (index, depth, color)")) {
      FrameFiles f;
      f.index = required(fj, "index", "in a frame").get<int>();
      f.timestamp = fj.value("timestamp", 0.0);
      f.depth = folder / required(fj, "depth", "in a frame: the depth image's path").get<std::string>();
      if (fj.contains("color")) f.color = folder / fj.at("color").get<std::string>();
      s.frames.push_back(f);
    }
  } catch (const json::exception& e) {
    throw InputError(file.string() + ": " + e.what() + kKeysHint);
  } catch (const std::invalid_argument& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  auto attach = [&](const fs::path& log, bool known) {
    if (!fs::exists(log)) return;
    const auto poses = readRedwoodLog(log);
    if (poses.size() != s.frames.size())
      throw InputError(log.string() + ": has " + std::to_string(poses.size()) +
                               " poses but the scan has " + std::to_string(s.frames.size()) + " frames");
    for (size_t i = 0; i < poses.size(); ++i)
      (known ? s.frames[i].T_world_cam_known : s.frames[i].T_world_cam_truth) = poses[i];
  };
  attach(folder / "poses.txt", true);
  if (fs::is_directory(folder / "groundtruth")) {
    s.groundtruth_dir = folder / "groundtruth";
    attach(s.groundtruth_dir / "trajectory.log", false);
  }
  return s;
}

void writeScanJson(const Scan& s) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["sensor"] = s.sensor;
  j["mirrored"] = s.mirrored;
  j["rig"] = rigName(s.rig);
  j["depth"] = intrinsicsToJson(s.depth_intrinsics);
  j["depth"]["scale"] = s.depth_scale;
  j["depth"]["min_depth"] = s.min_depth;
  j["depth"]["max_depth"] = s.max_depth;
  if (s.range_offset != 0) j["depth"]["range_offset"] = s.range_offset;
  if (s.hasColor()) {
    j["color"] = s.color_registered ? json{{"registered", true}} : intrinsicsToJson(s.color_intrinsics);
    j["color"]["registered"] = s.color_registered;
  }
  j["T_depth_color"] = matrixRowMajor(s.T_depth_color);
  json frames = json::array();
  for (const auto& f : s.frames) {
    json fj{{"index", f.index}, {"timestamp", f.timestamp},
            {"depth", fs::relative(f.depth, s.root).generic_string()}};
    if (!f.color.empty()) fj["color"] = fs::relative(f.color, s.root).generic_string();
    frames.push_back(fj);
  }
  j["frames"] = frames;
  writeFileAtomic(s.root / "scan.json", j.dump(2) + "\n");
}

ScanWriter::ScanWriter(fs::path root, Scan metadata, std::string color_extension)
    : root_(std::move(root)), scan_(std::move(metadata)), color_ext_(std::move(color_extension)) {
  scan_.root = root_;
  scan_.layout = ScanLayout::Native;
  scan_.frames.clear();
  scan_.depth_intrinsics.validate("depth intrinsics");
  fs::create_directories(root_ / "depth");
}

void ScanWriter::add(const Frame& frame) {
  const auto& K = scan_.depth_intrinsics;
  if (frame.depth.type() != CV_16UC1 || frame.depth.cols != K.width || frame.depth.rows != K.height)
    throw std::invalid_argument("ScanWriter: frame " + std::to_string(frame.index) +
                                " depth is not a CV_16UC1 image of the intrinsics' size");
  FrameFiles f;
  f.index = frame.index;
  f.timestamp = frame.timestamp;
  f.depth = root_ / "depth" / frameName(frame.index, ".png");
  writeImageAtomic(f.depth, frame.depth);
  if (!frame.color.empty()) {
    f.color = root_ / "color" / frameName(frame.index, color_ext_);
    writeImageAtomic(f.color, frame.color);
  }
  f.T_world_cam_known = frame.T_world_cam;
  scan_.frames.push_back(f);
}

Scan ScanWriter::finish() {
  if (scan_.frames.empty()) throw std::invalid_argument("ScanWriter: no frames were added");
  if (scan_.hasKnownPoses()) {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& f : scan_.frames) poses.push_back(*f.T_world_cam_known);
    writeRedwoodLog(root_ / "poses.txt", poses);
  }
  writeScanJson(scan_);
  return detail::readNativeScan(root_);
}

}  // namespace plantrec
