// PNG through libpng's low-level API (capture/image_codecs.hpp). Its errors come back through
// setjmp/longjmp: the functions that call setjmp keep every object they touch after it in their
// callers' frames (C11 7.13.2.1: a setjmp caller's own modified locals are indeterminate after
// the jump), and the callbacks libpng calls never let a C++ exception through its C frames.
#include <png.h>

#include <cstring>
#include <vector>

#include "capture/image_codecs.hpp"

namespace plantrec {
namespace {

// Larger images are refused before any allocation (a corrupt or hostile header).
constexpr png_uint_32 kMaxPngSide = 1 << 15;

struct PngState {
  const std::string* input = nullptr;  // decoding
  size_t position = 0;
  std::string* output = nullptr;       // encoding
  std::string error;
};

void onError(png_structp png, png_const_charp message) {
  auto* s = static_cast<PngState*>(png_get_error_ptr(png));
  try {
    s->error = message;
  } catch (...) {
  }
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}

void readBytes(png_structp png, png_bytep out, png_size_t n) {
  auto* s = static_cast<PngState*>(png_get_io_ptr(png));
  if (n > s->input->size() - s->position) png_error(png, "the data ends inside a chunk");
  std::memcpy(out, s->input->data() + s->position, n);
  s->position += n;
}
void writeBytes(png_structp png, png_bytep data, png_size_t n) {
  auto* s = static_cast<PngState*>(png_get_io_ptr(png));
  try {
    s->output->append(reinterpret_cast<const char*>(data), n);
  } catch (...) {
    png_error(png, "out of memory");
  }
}
void flushNothing(png_structp) {}

// PNG stores 16-bit samples big-endian; cv::Mat holds them in the host's order.
constexpr bool kHostLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// The transformations to 1, 3 or 4 channels of 8 or 16 bits in OpenCV's order.
void setReadTransforms(png_structp png, png_infop info) {
  const int type = png_get_color_type(png, info), bits = png_get_bit_depth(png, info);
  const bool transparency = png_get_valid(png, info, PNG_INFO_tRNS);
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (type == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (transparency) png_set_tRNS_to_alpha(png);
  if (!(type & PNG_COLOR_MASK_COLOR) && ((type & PNG_COLOR_MASK_ALPHA) || transparency)) png_set_gray_to_rgb(png);
  if (type & PNG_COLOR_MASK_COLOR || transparency) png_set_bgr(png);
  if (bits == 16 && kHostLittleEndian) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
}

bool readPng(png_structp png, png_infop info, PngState& state, cv::Mat& image, std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_read_fn(png, &state, readBytes);
  png_set_user_limits(png, kMaxPngSide, kMaxPngSide);
  png_read_info(png, info);
  setReadTransforms(png, info);
  const int channels = png_get_channels(png, info), bits = png_get_bit_depth(png, info);
  if (channels != 1 && channels != 3 && channels != 4) png_error(png, "unsupported channel layout");
  image.create(int(png_get_image_height(png, info)), int(png_get_image_width(png, info)), CV_MAKETYPE(bits == 16 ? CV_16U : CV_8U, channels));
  rows.resize(size_t(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[size_t(y)] = image.ptr(y);
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  return true;
}

bool writePng(png_structp png, png_infop info, PngState& state, const cv::Mat& image, int compression,
              std::vector<png_bytep>& rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &state, writeBytes, flushNothing);
  const int channels = image.channels();
  const int type = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA;
  png_set_IHDR(png, info, png_uint_32(image.cols), png_uint_32(image.rows), image.depth() == CV_16U ? 16 : 8, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, compression);
  png_write_info(png, info);
  if (image.depth() == CV_16U && kHostLittleEndian) png_set_swap(png);
  if (channels > 1) png_set_bgr(png);
  rows.resize(size_t(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[size_t(y)] = const_cast<png_bytep>(image.ptr(y));
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

DecodedImage decodePng(const std::string& bytes) {
  DecodedImage out;
  PngState state;
  state.input = &bytes;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<png_bytep> rows;
  bool ok = false;
  if (info) {
    try {
      ok = readPng(png, info, state, out.image, rows);
    } catch (const std::exception& e) {  // cv::Mat's allocation, outside libpng's frames
      state.error = e.what();
    }
  }
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  if (!ok) out = DecodedImage{cv::Mat(), state.error.empty() ? "not a decodable PNG" : state.error};
  return out;
}

std::optional<std::string> encodePng(const cv::Mat& image, int compression) {
  const int c = image.channels();
  if (image.empty() || (image.depth() != CV_8U && image.depth() != CV_16U) || (c != 1 && c != 3 && c != 4)) return std::nullopt;
  std::string bytes;
  PngState state;
  state.output = &bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, onError, onWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  std::vector<png_bytep> rows;
  const bool ok = info && writePng(png, info, state, image, compression, rows);
  png_destroy_write_struct(&png, info ? &info : nullptr);
  if (!ok) return std::nullopt;
  return bytes;
}

}  // namespace plantrec
