#include "fuse/pair_preparation.hpp"

#include <algorithm>

#include "capture/input_error.hpp"

namespace plantrec {
namespace {

void checkViews(const Scan& scan, int source, int target) {
  const std::string name = scan.root.string();
  if (source == target) throw InputError(name + ": --pair needs two different views (got " + std::to_string(source) + " twice)");
  for (int i : {source, target})
    if (i < 0 || size_t(i) >= scan.frames.size())
      throw InputError(name + ": frame " + std::to_string(i) + " does not exist (" + std::to_string(scan.frames.size()) +
                       " frames)");
}

// The pair first, then every k-th other frame: they teach the static background.
void preprocessFixedCamera(const Scan& scan, int source, int target, const ViewPreprocessingOptions& p, PreparedPair& out) {
  std::vector<Frame> frames{loadFrame(scan, size_t(source)), loadFrame(scan, size_t(target))};
  const size_t n = scan.frames.size(), step = std::max<size_t>(1, n / kStaticBackgroundFrames);
  for (size_t i = 0; i < n; i += step)
    if (int(i) != source && int(i) != target) frames.push_back(loadFrame(scan, i));
  const FixedCameraViews fixed = preprocessFixedCameraViews(frames, scan, p, 2);
  out.source = fixed.views[0].cloud, out.target = fixed.views[1].cloud;
  if (fixed.views[0].up) out.inputs.source_up = fixed.views[0].up->cast<double>();
  if (fixed.views[1].up) out.inputs.target_up = fixed.views[1].up->cast<double>();
  out.inputs.turntable_axis = fixed.axis;
}

void preprocessEach(const Scan& scan, int source, int target, const ViewPreprocessingOptions& p, PreparedPair& out) {
  for (int k = 0; k < 2; ++k) {
    ViewPreprocessingReport report;
    const Frame f = loadFrame(scan, size_t(k == 0 ? source : target));
    (k == 0 ? out.source : out.target) = preprocessView(f, scan, p, &report);
    if (report.up) (k == 0 ? out.inputs.source_up : out.inputs.target_up) = report.up->cast<double>();
  }
}

}  // namespace

PreparedPair preparePair(const Scan& scan, int source, int target, const ViewPreprocessingOptions& p,
                         PairBackground background) {
  checkViews(scan, source, target);
  PreparedPair out;
  if (background == PairBackground::RemoveStatic) preprocessFixedCamera(scan, source, target, p, out);
  else preprocessEach(scan, source, target, p, out);
  const auto& fs = scan.frames[size_t(source)];
  const auto& ft = scan.frames[size_t(target)];
  if (fs.T_world_cam_truth && ft.T_world_cam_truth) out.truth = ft.T_world_cam_truth->inverse() * *fs.T_world_cam_truth;
  const Frame target_frame = loadFrame(scan, size_t(target));  // unmasked: the free-space test needs all it saw
  out.inputs.target_view = TargetView{scan.depth_intrinsics, target_frame.depth, target_frame.depth_scale};
  return out;
}

}  // namespace plantrec
