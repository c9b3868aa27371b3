// PNG and JPEG in memory, through libpng and libjpeg(-turbo) directly: OpenCV's imgcodecs,
// which did this before, brings GDAL and ~110 more shared libraries with it on Debian, and loading
// them was 0.11 of the 0.22 s every plantrec call took to start (`plantrec --version`: 0.10-0.11 s
// without them; 73 shared libraries loaded instead of 186).
// Images are cv::Mats in OpenCV's channel order (BGR, BGRA), 8 or 16 bits per channel.
#pragma once

#include <optional>
#include <string>
#include <opencv2/core.hpp>

namespace plantrec {

// What went wrong, from the codec's own message; empty on success.
struct DecodedImage {
  cv::Mat image;
  std::string error;
};

// Any PNG: grey, grey + alpha, RGB, RGBA or palette, 1-16 bits, interlaced or not. Comes back
// as 1 (grey), 3 (BGR) or 4 (BGRA) channels of 8 or 16 bits (16-bit values exactly as stored;
// bit depths below 8 widened to 8; palette expanded to BGR(A); grey + alpha as BGRA).
DecodedImage decodePng(const std::string& bytes);
// A baseline or progressive JPEG: grey as 1 channel, colour (YCbCr, RGB) as BGR. CMYK and YCCK
// come back with an error.
DecodedImage decodeJpeg(const std::string& bytes);

// 1, 3 (BGR) or 4 (BGRA) channels, 8 or 16 bits; zlib `compression` 0-9. Empty: not encodable.
std::optional<std::string> encodePng(const cv::Mat& image, int compression = 1);
// 1 or 3 (BGR) channels of 8 bits; `quality` 1-100. Empty: not encodable.
std::optional<std::string> encodeJpeg(const cv::Mat& image, int quality = 95);

}  // namespace plantrec
