#include "capture/npy_depth.hpp"
#include "capture/input_error.hpp"

#include <cmath>
#include <cstring>
#include <regex>
#include <stdexcept>
#include <string>

#include "capture/atomic_file.hpp"

namespace plantrec {
namespace {

[[noreturn]] void fail(const std::filesystem::path& p, const std::string& why) {
  throw InputError(p.string() + ": " + why);
}

constexpr long long kMaxSide = 100000;  // pixels per axis

struct NpyHeader {
  std::string dtype;
  long long rows = 0, cols = 0;
  size_t data_offset = 0;
};

// NumPy's format (numpy.lib.format, versions 1-3): "\x93NUMPY", major, minor, a little-endian
// header length (2 bytes in v1, 4 in v2/v3), then a Python dict literal with 'descr',
// 'fortran_order' and 'shape'.
NpyHeader parseHeader(const std::filesystem::path& p, const std::string& b) {
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) fail(p, "not a NumPy .npy file (no \\x93NUMPY magic)");
  const int major = (unsigned char)b[6];
  if (major < 1 || major > 3) fail(p, "unsupported .npy version " + std::to_string(major));
  const size_t len_bytes = major == 1 ? 2 : 4, start = 8 + len_bytes;
  if (b.size() < start) fail(p, ".npy header is cut off");
  size_t len = 0;
  for (size_t k = 0; k < len_bytes; ++k) len |= size_t((unsigned char)b[8 + k]) << (8 * k);
  if (len > b.size() - start) fail(p, ".npy header is longer than the file");
  const std::string h = b.substr(start, len);
  std::smatch m;
  NpyHeader out;
  if (!std::regex_search(h, m, std::regex("'descr'\\s*:\\s*'([^']*)'"))) fail(p, ".npy header has no 'descr'");
  out.dtype = m[1];
  if (!std::regex_search(h, m, std::regex("'fortran_order'\\s*:\\s*(True|False)"))) fail(p, ".npy header has no 'fortran_order'");
  if (m[1] == "True") fail(p, "the array is in Fortran order; save it with numpy.ascontiguousarray");
  if (!std::regex_search(h, m, std::regex("'shape'\\s*:\\s*\\(\\s*(\\d{1,7})\\s*,\\s*(\\d{1,7})\\s*,?\\s*\\)")))
    fail(p, "the array is not 2-D (a depth frame is H x W)");
  out.rows = std::stoll(m[1]), out.cols = std::stoll(m[2]);
  if (out.rows < 1 || out.cols < 1 || out.rows > kMaxSide || out.cols > kMaxSide) fail(p, "impossible array shape");
  out.data_offset = start + len;
  return out;
}

template <typename T>
cv::Mat toMillimetres(const char* data, long long rows, long long cols) {
  cv::Mat out(int(rows), int(cols), CV_16UC1);
  for (long long i = 0; i < rows * cols; ++i) {
    T v;
    std::memcpy(&v, data + size_t(i) * sizeof(T), sizeof(T));
    const double mm = double(v);
    out.at<uint16_t>(int(i / cols), int(i % cols)) =
        std::isfinite(mm) && mm > 0 && mm < 65535.5 ? uint16_t(std::lround(mm)) : uint16_t(0);
  }
  return out;
}

}  // namespace

cv::Mat readNpyDepth(const std::filesystem::path& path) {
  const std::string b = readFileBytes(path);
  const NpyHeader h = parseHeader(path, b);
  size_t item = 0;
  if (h.dtype == "<f4") item = 4;
  else if (h.dtype == "<f8") item = 8;
  else if (h.dtype == "<u2") item = 2;
  else fail(path, "unsupported dtype '" + h.dtype + "' (depth in millimetres as float32, float64 or uint16)");
  const size_t need = size_t(h.rows) * size_t(h.cols) * item;  // below 8e10: no overflow
  if (b.size() - h.data_offset < need) fail(path, ".npy data is shorter than its shape says (truncated?)");
  const char* data = b.data() + h.data_offset;
  if (item == 4) return toMillimetres<float>(data, h.rows, h.cols);
  if (item == 8) return toMillimetres<double>(data, h.rows, h.cols);
  return toMillimetres<uint16_t>(data, h.rows, h.cols);
}

}  // namespace plantrec
