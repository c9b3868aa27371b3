// Reading and writing depth (uint16) and colour images with checks that name the file.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace plantrec {

// A 16-bit single-channel PNG. Throws std::runtime_error naming the file when it is missing,
// truncated, not decodable, 8-bit, multi-channel, or (when expected_size is non-empty) of
// another size.
// A .npy file (Python capture scripts: float millimetres) is read with readNpyDepth.
cv::Mat readDepthImage(const std::filesystem::path& path, cv::Size expected_size = {});

// An 8-bit colour JPEG or PNG as BGR (CV_8UC3); grey images are expanded to three channels.
cv::Mat readColorImage(const std::filesystem::path& path);

// Encodes by extension (.png, .jpg) and writes atomically. Depth must be CV_16UC1 and .png.
void writeImageAtomic(const std::filesystem::path& path, const cv::Mat& image,
                      int jpeg_quality = 95);

}  // namespace plantrec
