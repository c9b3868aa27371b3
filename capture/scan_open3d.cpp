// The Open3D / Redwood layout: color/, depth/, camera_intrinsic.json, optional trajectory.log.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "capture/input_error.hpp"
#include "capture/scan_readers.hpp"
#include "capture/trajectory.hpp"

namespace plantrec {

namespace fs = std::filesystem;

const std::vector<std::string> detail::kDepthFrameExtensions{".png", ".npy"};
const std::vector<std::string> detail::kColorFrameExtensions{".jpg", ".jpeg", ".png"};

std::vector<fs::path> detail::filesWithExtensions(const fs::path& dir, const std::vector<std::string>& extensions) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
    if (e.is_regular_file() && std::find(extensions.begin(), extensions.end(), ext) != extensions.end())
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());  // any zero-padding: sorted by name
  return files;
}

CameraIntrinsics detail::readOpen3DIntrinsics(const fs::path& file) {
  const nlohmann::json j = readJsonFile(file);
  CameraIntrinsics K;
  try {
    K.width = j.at("width").get<int>();
    K.height = j.at("height").get<int>();
    const auto m = j.at("intrinsic_matrix").get<std::vector<double>>();
    if (m.size() != 9) throw std::invalid_argument("intrinsic_matrix must have 9 values");
    // Column-major 3x3: [fx 0 0, 0 fy 0, cx cy 1].
    K.fx = m[0];
    K.fy = m[4];
    K.cx = m[6];
    K.cy = m[7];
    K.validate("intrinsics");
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(file.string() + ": " + e.what());
  }
  return K;
}

Scan detail::readOpen3DScan(const fs::path& folder, const ScanOpenOptions& options) {
  Scan s;
  s.root = folder;
  s.layout = ScanLayout::Open3D;
  s.sensor = "unknown";  // the layout does not record it
  const fs::path intr = folder / "camera_intrinsic.json";
  if (fs::exists(intr)) s.depth_intrinsics = readOpen3DIntrinsics(intr);
  else if (options.intrinsics) s.depth_intrinsics = *options.intrinsics;
  else
    throw InputError(intr.string() + ": missing. A folder of depth/ (and color/) frames needs its camera: "
                             "`plantrec init-scan " + folder.string() + "` writes a scan.json with Kinect v2 defaults "
                             "(docs/scan-format.md), or give Open3D's camera_intrinsic.json (width, height, intrinsic_matrix), or "
                             "--intrinsics fx,fy,cx,cy,width,height");
  s.color_intrinsics = s.depth_intrinsics;
  s.color_registered = true;
  // JPEGs too, so that an 8-bit depth frame is refused by name rather than overlooked.
  const auto depth = filesWithExtensions(folder / "depth", {".png", ".npy", ".jpg", ".jpeg"});
  const auto color = filesWithExtensions(folder / "color", kColorFrameExtensions);
  if (depth.empty()) throw InputError((folder / "depth").string() + ": no depth images");
  if (!color.empty() && color.size() != depth.size())
    throw InputError(folder.string() + ": " + std::to_string(color.size()) + " colour images but " +
                             std::to_string(depth.size()) + " depth images");
  for (size_t i = 0; i < depth.size(); ++i) {
    FrameFiles f;
    f.index = static_cast<int>(i);
    f.depth = depth[i];
    if (!color.empty()) f.color = color[i];
    s.frames.push_back(f);
  }
  const fs::path log = folder / "trajectory.log";
  if (fs::exists(log)) {
    const auto poses = readRedwoodLog(log);
    if (poses.size() != s.frames.size())
      throw InputError(log.string() + ": has " + std::to_string(poses.size()) +
                               " poses but the folder has " + std::to_string(s.frames.size()) + " frames");
    // Redwood trajectories are ground truth: used for evaluation, never fed to the pipeline.
    for (size_t i = 0; i < poses.size(); ++i) s.frames[i].T_world_cam_truth = poses[i];
  }
  return s;
}

}  // namespace plantrec
