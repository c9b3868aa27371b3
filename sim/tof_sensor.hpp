// A time-of-flight depth camera (Kinect v2 by default) rendering a RayScene: mixed (flying)
// pixels from 5 rays per pixel (where the pixel may see two surfaces) weighted by IR amplitude, dropouts of weak and grazing returns,
// Fankhauser axial noise, lateral noise at edges, multipath bias, 1 mm quantisation.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "sim/ray_scene.hpp"
#include "sim/tof_sensor_model.hpp"

namespace plantrec {

struct DepthRender {
  cv::Mat depth;      // CV_16UC1, millimetres, 0 = no measurement
  cv::Mat truth;      // CV_32FC1, noise-free depth of the pixel centre ray (m), 0 = nothing hit
  cv::Mat object_id;  // CV_32SC1, scene object of the centre ray, -1 = nothing
  cv::Mat amplitude;  // CV_32FC1, IR amplitude of the pixel
};

enum class RenderTruth { Without, With };

class TofSensor {
 public:
  explicit TofSensor(TofSensorModel model);
  const TofSensorModel& model() const { return model_; }

  // Renders one frame from T_world_cam. Noise depends only on (seed, frame, pixel), so the
  // result is the same for any thread count. truth/object_id/amplitude only with RenderTruth::With.
  DepthRender render(const RayScene& scene, const Eigen::Isometry3d& T_world_cam, uint64_t seed, uint64_t frame,
                     RenderTruth truth = RenderTruth::Without) const;


 private:
  TofSensorModel model_;
  std::vector<Eigen::Vector3f> centre_rays_;  // camera frame, (x/z, y/z, 1), per pixel
  std::vector<Eigen::Vector3f> corner_rays_;  // (W+1) x (H+1) at the pixel corners
};

}  // namespace plantrec
