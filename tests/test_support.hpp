// Helpers shared by the tests: temporary folders, synthetic depth images, the CLI runner.
#pragma once

#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "capture/camera.hpp"
#include "capture/point_cloud.hpp"

namespace plantrec::test {

// A fresh, empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::string& tag);
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Where ../shared/data is, or empty when it is absent (tests then GTEST_SKIP).
std::filesystem::path sharedData();

// Depth image (uint16 mm) of a plane z = z0 + slope_x * x seen by camera K.
cv::Mat planeDepth(const CameraIntrinsics& K, double z0, double slope_x = 0.0);

// Writes bytes to a file (for corrupt inputs).
void writeBytes(const std::filesystem::path& p, const std::string& bytes);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
// Runs the plantrec binary with the given arguments (a shell-quoted string).
CommandResult runPlantrec(const std::string& args);

// The six faces of an axis-aligned box of half-sizes `half` about `centre`, sampled on a grid
// of `spacing`, with their outward normals: a surface that fixes all six degrees of freedom.
PointCloud boxSurface(const Eigen::Vector3f& half, float spacing, const Eigen::Vector3f& centre = Eigen::Vector3f::Zero());

// Median distance from each point of `a` to its nearest neighbour in `b` (PCL k-d tree).
double medianNearestDistance(const PointCloud& a, const PointCloud& b);

}  // namespace plantrec::test
