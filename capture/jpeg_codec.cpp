// JPEG through libjpeg(-turbo) (capture/image_codecs.hpp), its default (islow) DCT as OpenCV
// used it. Errors come back through setjmp/longjmp, with the same care as png_codec.cpp: the
// functions that call setjmp keep what they touch after it in their callers' frames.
#include <cstdio>  // jpeglib.h needs FILE
#include <csetjmp>
#include <cstdlib>

#include <jpeglib.h>

#include "capture/image_codecs.hpp"

namespace plantrec {
namespace {

// Larger images are refused before any allocation (a corrupt or hostile header).
constexpr JDIMENSION kMaxJpegSide = 1 << 15;

struct JpegErrors {
  jpeg_error_mgr manager;  // first: libjpeg hands back a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = {};
};

void onError(j_common_ptr c) {
  auto* e = reinterpret_cast<JpegErrors*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}
void onMessage(j_common_ptr) {}  // warnings (a corrupt but decodable stream) stay silent

void initErrors(JpegErrors& e) {
  jpeg_std_error(&e.manager);
  e.manager.error_exit = onError;
  e.manager.output_message = onMessage;
}

// `error` set when the stream is decodable but not as an image here (CMYK).
bool readJpeg(jpeg_decompress_struct& d, JpegErrors& e, const std::string& bytes, cv::Mat& image, std::string& error) {
  if (setjmp(e.jump)) return false;
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&d, TRUE);
  if (d.jpeg_color_space == JCS_CMYK || d.jpeg_color_space == JCS_YCCK) {
    error = "CMYK JPEG images are not supported (save it as RGB)";
    return false;
  }
  if (d.image_width > kMaxJpegSide || d.image_height > kMaxJpegSide) {
    error = "JPEG image too large";
    return false;
  }
  d.out_color_space = d.num_components == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&d);
  image.create(int(d.output_height), int(d.output_width), d.output_components == 1 ? CV_8UC1 : CV_8UC3);
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = image.ptr(int(d.output_scanline));
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  return true;
}

bool writeJpeg(jpeg_compress_struct& c, JpegErrors& e, const cv::Mat& image, int quality, unsigned char*& buffer,
               unsigned long& size) {
  if (setjmp(e.jump)) return false;
  jpeg_create_compress(&c);
  jpeg_mem_dest(&c, &buffer, &size);
  c.image_width = JDIMENSION(image.cols);
  c.image_height = JDIMENSION(image.rows);
  c.input_components = image.channels();
  c.in_color_space = image.channels() == 1 ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(image.ptr(int(c.next_scanline)));
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  return true;
}

}  // namespace

DecodedImage decodeJpeg(const std::string& bytes) {
  DecodedImage out;
  JpegErrors errors;
  initErrors(errors);
  jpeg_decompress_struct d{};
  d.err = &errors.manager;
  bool ok = false;
  try {
    ok = readJpeg(d, errors, bytes, out.image, out.error);
  } catch (const std::exception& e) {  // cv::Mat's allocation, outside libjpeg's frames
    out.error = e.what();
  }
  if (!ok && out.error.empty()) out.error = errors.message[0] ? errors.message : "not a decodable JPEG";
  jpeg_destroy_decompress(&d);
  if (!ok) out.image = cv::Mat();
  return out;
}

std::optional<std::string> encodeJpeg(const cv::Mat& image, int quality) {
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) return std::nullopt;
  JpegErrors errors;
  initErrors(errors);
  jpeg_compress_struct c{};
  c.err = &errors.manager;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const bool ok = writeJpeg(c, errors, image, quality, buffer, size);
  jpeg_destroy_compress(&c);
  std::optional<std::string> out;
  if (ok) out = std::string(reinterpret_cast<const char*>(buffer), size);
  std::free(buffer);
  return out;
}

}  // namespace plantrec
