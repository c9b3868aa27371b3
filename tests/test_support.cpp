#include "test_support.hpp"

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <random>
#include <sys/wait.h>

#include "capture/pixel_rays.hpp"

namespace plantrec::test {

namespace fs = std::filesystem;

TempDir::TempDir(const std::string& tag) {
  static int counter = 0;
  path_ = fs::temp_directory_path() /
          ("plantrec-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}
TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path sharedData() {
  const fs::path p = PLANTREC_SHARED_DATA;
  return fs::is_directory(p) ? fs::canonical(p) : fs::path();
}

cv::Mat planeDepth(const CameraIntrinsics& K, double z0, double slope_x) {
  cv::Mat depth(K.height, K.width, CV_16UC1);
  const auto rays = pixelRays(K);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) {
      // Ray p = z r meets z = z0 + s x  ->  z = z0 / (1 - s r_x).
      const double rx = rays[size_t(v) * K.width + u].x();
      const double z = z0 / (1.0 - slope_x * rx);
      depth.at<uint16_t>(v, u) = uint16_t(std::lround(z * 1000.0));
    }
  return depth;
}

void writeBytes(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

CommandResult runPlantrec(const std::string& args) {
  CommandResult r;
  const std::string cmd = std::string(PLANTREC_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

double medianNearestDistance(const PointCloud& a, const PointCloud& b) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cb(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : b.points) cb->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cb);
  std::vector<double> d;
  d.reserve(a.size());
  pcl::Indices idx(1);
  std::vector<float> dist(1);
  for (const auto& p : a.points)
    if (tree.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, idx, dist) == 1) d.push_back(std::sqrt(dist[0]));
  if (d.empty()) return INFINITY;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

PointCloud boxSurface(const Eigen::Vector3f& half, float spacing, const Eigen::Vector3f& centre) {
  PointCloud c;
  for (int axis = 0; axis < 3; ++axis)
    for (float side : {-1.f, 1.f}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      for (float s = -half[a]; s <= half[a]; s += spacing)
        for (float t = -half[b]; t <= half[b]; t += spacing) {
          Eigen::Vector3f p, n = Eigen::Vector3f::Zero();
          p[axis] = side * half[axis], p[a] = s, p[b] = t, n[axis] = side;
          c.points.push_back(p + centre);
          c.normals.push_back(n);
        }
    }
  return c;
}

}  // namespace plantrec::test
