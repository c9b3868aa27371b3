// Depth frames saved by Python capture scripts (pylibfreenect2, pykinect2): NumPy .npy arrays
// of H x W, float32 or float64 millimetres (or uint16 millimetres), C order.
#pragma once

#include <filesystem>

#include <opencv2/core.hpp>

namespace plantrec {

// The frame as CV_16UC1 millimetres: rounded; NaN, infinite, negative or zero values and
// values beyond 65.535 m are 0 (no measurement). Throws std::runtime_error naming the file for
// anything else than a 2-D little-endian float32/float64/uint16 array in C order, or a file
// whose data is shorter than its header says.
cv::Mat readNpyDepth(const std::filesystem::path& path);

}  // namespace plantrec
