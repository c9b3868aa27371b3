// Camera-to-world trajectories on disk: Redwood/Open3D `.log` and TUM `groundtruth.txt`.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace plantrec {

// Throws std::invalid_argument("<what>: ...") unless M is finite, its last row is 0 0 0 1
// and its rotation block is orthonormal with determinant +1 (tolerance 1e-3).
Eigen::Isometry3d rigidFromMatrix(const Eigen::Matrix4d& M, const std::string& what);

// Redwood `.log`: per pose a line "i i i+1" then four rows of the 4x4 camera-to-world matrix.
std::vector<Eigen::Isometry3d> readRedwoodLog(const std::filesystem::path& path);
void writeRedwoodLog(const std::filesystem::path& path, const std::vector<Eigen::Isometry3d>& T_world_cam);

// TUM: lines "timestamp tx ty tz qx qy qz qw", '#' comments.
std::vector<std::pair<double, Eigen::Isometry3d>> readTumTrajectory(const std::filesystem::path& path);

}  // namespace plantrec
