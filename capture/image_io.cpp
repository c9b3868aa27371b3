#include "capture/image_io.hpp"
#include "capture/input_error.hpp"

#include <algorithm>

#include "capture/npy_depth.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "capture/atomic_file.hpp"
#include "capture/image_codecs.hpp"

namespace plantrec {
namespace {

// zlib level 1: the simulator writes two 16-bit PNGs per frame (depth, truth), and higher levels
// cost several times the time for a few per cent of size.
constexpr int kPngCompression = 1;

[[noreturn]] void fail(const std::filesystem::path& p, const std::string& why) {
  throw InputError(p.string() + ": " + why);
}

bool isPng(const std::string& b) { return b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }
bool isJpeg(const std::string& b) {
  return b.size() >= 3 && (unsigned char)b[0] == 0xFF && (unsigned char)b[1] == 0xD8;
}

// Decoders fill a cut-off image with grey and return success (libjpeg) or print a warning, so
// completeness is checked on the bytes: a PNG ends with its IEND chunk, a JPEG with EOI (FFD9).
void checkComplete(const std::filesystem::path& p, const std::string& b) {
  if (isPng(b)) {
    if (b.size() < 20 || b.find("IEND", b.size() - 12) == std::string::npos)
      fail(p, "PNG file is truncated (no IEND chunk at the end)");
  } else if (isJpeg(b)) {
    size_t end = b.size();
    while (end > 2 && b[end - 1] == '\0') --end;  // some writers pad with zeros
    if (end < 4 || (unsigned char)b[end - 2] != 0xFF || (unsigned char)b[end - 1] != 0xD9)
      fail(p, "JPEG file is truncated (no end-of-image marker)");
  }
}

cv::Mat decode(const std::filesystem::path& p) {
  const std::string bytes = readFileBytes(p);  // names the file: missing, unreadable, or a folder
  if (bytes.empty()) fail(p, "file is empty");
  checkComplete(p, bytes);
  const bool png = isPng(bytes);
  if (!png && !isJpeg(bytes)) fail(p, "cannot decode image (neither PNG nor JPEG)");
  const DecodedImage d = png ? decodePng(bytes) : decodeJpeg(bytes);
  if (d.image.empty()) fail(p, "cannot decode image: " + d.error);
  return d.image;
}

}  // namespace

cv::Mat readDepthImage(const std::filesystem::path& path, cv::Size expected_size) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  cv::Mat img = ext == ".npy" ? readNpyDepth(path) : decode(path);
  if (img.channels() != 1)
    fail(path, "depth image has " + std::to_string(img.channels()) +
                   " channels; expected a single-channel 16-bit image");
  if (img.depth() != CV_16U)
    fail(path, std::string("depth image is ") + (img.depth() == CV_8U ? "8-bit" : "not 16-bit") +
                   "; expected 16-bit unsigned (uint16 depth units, 0 = no measurement)");
  if (!expected_size.empty() && img.size() != expected_size)
    fail(path, "depth image is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                   " but the intrinsics say " + std::to_string(expected_size.width) + "x" +
                   std::to_string(expected_size.height));
  return img;
}

cv::Mat readColorImage(const std::filesystem::path& path) {
  cv::Mat img = decode(path);
  if (img.depth() != CV_8U)
    fail(path, "colour image is not 8-bit per channel");
  if (img.channels() == 1) cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
  else if (img.channels() == 4) cv::cvtColor(img, img, cv::COLOR_BGRA2BGR);
  else if (img.channels() != 3) fail(path, "colour image has an unsupported channel count");
  return img;
}

void writeImageAtomic(const std::filesystem::path& path, const cv::Mat& image, int jpeg_quality) {
  const std::string ext = path.extension().string();
  std::optional<std::string> bytes;
  if (ext == ".jpg" || ext == ".jpeg") bytes = encodeJpeg(image, jpeg_quality);
  else if (ext == ".png") bytes = encodePng(image, kPngCompression);
  else fail(path, "unsupported image extension (use .png or .jpg)");
  if (!bytes) fail(path, "cannot encode image");
  writeFileAtomic(path, *bytes);
}

}  // namespace plantrec
