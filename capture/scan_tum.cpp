// The TUM RGB-D layout: rgb.txt and depth.txt (timestamp path), depth scaled by 5000,
// optional groundtruth.txt; colour and depth matched by nearest timestamp.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "capture/input_error.hpp"
#include "capture/scan_readers.hpp"
#include "capture/trajectory.hpp"

namespace plantrec {

namespace fs = std::filesystem;

namespace {

struct Stamped {
  double t;
  fs::path path;
};

std::vector<Stamped> readList(const fs::path& folder, const std::string& name) {
  const fs::path file = folder / name;
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open");
  std::vector<Stamped> list;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    Stamped s;
    std::string rel;
    if (!(ss >> s.t >> rel) || !std::isfinite(s.t))
      throw InputError(file.string() + ":" + std::to_string(line_no) + ": expected 'timestamp path'");
    s.path = folder / rel;
    list.push_back(s);
  }
  std::sort(list.begin(), list.end(), [](const Stamped& a, const Stamped& b) { return a.t < b.t; });
  return list;
}

// Index of the entry nearest in time to t (list sorted by time), or -1 if none within max_dt.
template <typename T, typename TimeOf>
int nearest(const std::vector<T>& list, double t, double max_dt, TimeOf time_of) {
  auto it = std::lower_bound(list.begin(), list.end(), t,
                             [&](const T& e, double v) { return time_of(e) < v; });
  int best = -1;
  double best_dt = max_dt;
  for (auto c : {it, it == list.begin() ? it : it - 1}) {
    if (c == list.end()) continue;
    const double dt = std::abs(time_of(*c) - t);
    if (dt <= best_dt) best_dt = dt, best = static_cast<int>(c - list.begin());
  }
  return best;
}

}  // namespace

Scan detail::readTumScan(const fs::path& folder, const ScanOpenOptions& options) {
  Scan s;
  s.root = folder;
  s.layout = ScanLayout::Tum;
  s.sensor = "unknown";  // the layout does not record it
  s.depth_scale = 5000;
  if (options.intrinsics) {
    s.depth_intrinsics = *options.intrinsics;
    s.depth_intrinsics.validate("intrinsics given for " + folder.string());
  } else if (fs::exists(folder / "camera_intrinsic.json")) {
    s.depth_intrinsics = readOpen3DIntrinsics(folder / "camera_intrinsic.json");
  } else {
    throw InputError(folder.string() +
                             ": TUM folder without intrinsics: add camera_intrinsic.json or pass --intrinsics");
  }
  s.color_intrinsics = s.depth_intrinsics;
  s.color_registered = true;
  const auto depth = readList(folder, "depth.txt");
  const auto rgb = fs::exists(folder / "rgb.txt") ? readList(folder, "rgb.txt") : std::vector<Stamped>{};
  std::vector<std::pair<double, Eigen::Isometry3d>> gt;
  if (fs::exists(folder / "groundtruth.txt")) gt = readTumTrajectory(folder / "groundtruth.txt");
  std::sort(gt.begin(), gt.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const double max_dt = options.tum_max_time_difference;
  for (const auto& d : depth) {
    FrameFiles f;
    f.index = static_cast<int>(s.frames.size());
    f.timestamp = d.t;
    f.depth = d.path;
    const int c = nearest(rgb, d.t, max_dt, [](const Stamped& e) { return e.t; });
    if (c >= 0) f.color = rgb[c].path;
    const int g = nearest(gt, d.t, max_dt, [](const auto& e) { return e.first; });
    if (g >= 0) f.T_world_cam_truth = gt[g].second;
    s.frames.push_back(f);
  }
  if (s.frames.empty()) throw InputError((folder / "depth.txt").string() + ": lists no frames");
  return s;
}

}  // namespace plantrec
