#include "fuse/pair_preparation.hpp"

#include <algorithm>
#include <array>

#include "capture/input_error.hpp"
#include "capture/parallel_for.hpp"
#include "capture/plant_axis.hpp"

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
void preprocessFixedCamera(const Scan& scan, const Frame& source_frame, const Frame& target_frame, int source, int target,
                           const ViewPreprocessingOptions& p, PreparedPair& out) {
  std::vector<Frame> frames{source_frame, target_frame};
  const size_t n = scan.frames.size(), step = std::max<size_t>(1, n / kStaticBackgroundFrames);
  for (size_t i = 0; i < n; i += step)
    if (int(i) != source && int(i) != target) frames.push_back(loadFrame(scan, i));
  const FixedCameraViews fixed = preprocessFixedCameraViews(frames, scan, p, 2);
  out.source = fixed.views[0].cloud, out.target = fixed.views[1].cloud;
  if (fixed.views[0].up) out.inputs.source_up = fixed.views[0].up->cast<double>();
  if (fixed.views[1].up) out.inputs.target_up = fixed.views[1].up->cast<double>();
  out.inputs.turntable_axis = fixed.axis;
}

void preprocessEach(const Scan& scan, const Frame& source_frame, const Frame& target_frame, const ViewPreprocessingOptions& p,
                    PreparedPair& out) {
  ViewPreprocessingReport rs, rt;
  const std::array<const Frame*, 2> frames{&source_frame, &target_frame};
  const std::array<PointCloud*, 2> clouds{&out.source, &out.target};
  const std::array<ViewPreprocessingReport*, 2> reports{&rs, &rt};
  // One view per thread (each view's own parallel loops then run on one).
  parallelForEach(2, [&](size_t k) { *clouds[k] = preprocessView(*frames[k], scan, p, reports[k]); }, [](int, int) {});
  if (rs.up) out.inputs.source_up = rs.up->cast<double>();
  if (rt.up) out.inputs.target_up = rt.up->cast<double>();
  // The plant's axis where the clouds are the plant alone (as reconstructScan finds it).
  if (p.isolate_plant && rs.floor && rt.floor) {
    out.inputs.source_axis_point = plantAxisPoint(out.source, rs.floor->cast<double>());
    out.inputs.target_axis_point = plantAxisPoint(out.target, rt.floor->cast<double>());
  }
}

}  // namespace

PreparedPair preparePair(const Scan& scan, int source, int target, const ViewPreprocessingOptions& p,
                         PairBackground background) {
  checkViews(scan, source, target);
  PreparedPair out;
  Frame source_frame, target_frame;
  const std::array<Frame*, 2> frames{&source_frame, &target_frame};
  const std::array<int, 2> views{source, target};
  parallelForEach(2, [&](size_t k) { *frames[k] = loadFrame(scan, size_t(views[k])); }, [](int, int) {});
  if (background == PairBackground::RemoveStatic) preprocessFixedCamera(scan, source_frame, target_frame, source, target, p, out);
  else preprocessEach(scan, source_frame, target_frame, p, out);
  const auto& fs = scan.frames[size_t(source)];
  const auto& ft = scan.frames[size_t(target)];
  if (fs.T_world_cam_truth && ft.T_world_cam_truth) out.truth = ft.T_world_cam_truth->inverse() * *fs.T_world_cam_truth;
  // The target's depth as recorded (preprocessing reads frames, never masks them): the
  // free-space test needs all the camera saw.
  out.inputs.target_view = TargetView{scan.depth_intrinsics, target_frame.depth, target_frame.depth_scale, scan.range_offset};
  return out;
}

}  // namespace plantrec
