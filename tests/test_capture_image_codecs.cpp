// PNG and JPEG through libpng and libjpeg (capture/image_codecs.hpp) against OpenCV's imgcodecs,
// which plantrec used before and which the tests alone still link: the same pixels both ways.
#include <gtest/gtest.h>

#include <png.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/image_codecs.hpp"

using namespace plantrec;

namespace {

cv::Mat randomImage(int type, unsigned seed) {
  cv::Mat m(37, 53, type);  // odd sizes: no row padding hides an off-by-one
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, m.depth() == CV_16U ? 65536 : 256);
  return m;
}

std::string bytesOf(const std::vector<uchar>& v) { return std::string(v.begin(), v.end()); }
std::vector<uchar> bufferOf(const std::string& s) { return std::vector<uchar>(s.begin(), s.end()); }

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

// A smooth picture (JPEG's blocks compress it without ringing that would hide a channel swap).
cv::Mat gradient() {
  cv::Mat m(48, 64, CV_8UC3);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x) m.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(4 * x), uchar(5 * y), uchar(200));
  return m;
}

// A PNG of the kinds OpenCV does not write (palette, transparency, grey + alpha, Adam7
// interlacing), written with libpng itself: `rows` as PNG stores them (big-endian 16-bit).
struct PngSpec {
  int width = 5, height = 3, bit_depth = 8, color_type = PNG_COLOR_TYPE_GRAY;
  bool interlaced = false;
  std::vector<png_color> palette;
  std::vector<png_byte> transparency;  // palette alpha
  std::vector<std::vector<png_byte>> rows;
};
void appendBytes(png_structp png, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), n);
}
std::string writeWithLibpng(PngSpec spec) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(png, &out, appendBytes, nullptr);
  png_set_IHDR(png, info, png_uint_32(spec.width), png_uint_32(spec.height), spec.bit_depth, spec.color_type,
               spec.interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!spec.palette.empty()) png_set_PLTE(png, info, spec.palette.data(), int(spec.palette.size()));
  if (!spec.transparency.empty()) png_set_tRNS(png, info, spec.transparency.data(), int(spec.transparency.size()), nullptr);
  std::vector<png_bytep> rows;
  for (auto& r : spec.rows) rows.push_back(r.data());
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace

TEST(ImageCodecs, PalettesTransparencyGreyAlphaAndInterlacingComeBackInOpenCvsLayout) {
  PngSpec pal;
  pal.color_type = PNG_COLOR_TYPE_PALETTE;
  pal.interlaced = true;
  pal.palette = {{255, 0, 0}, {0, 255, 0}, {10, 20, 30}};  // RGB
  pal.rows = {{0, 1, 2, 0, 1}, {2, 2, 2, 2, 2}, {1, 0, 1, 0, 1}};
  DecodedImage d = decodePng(writeWithLibpng(pal));
  ASSERT_TRUE(d.error.empty()) << d.error;
  ASSERT_EQ(d.image.type(), CV_8UC3);
  EXPECT_EQ(d.image.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255)) << "red, in BGR";
  EXPECT_EQ(d.image.at<cv::Vec3b>(1, 3), cv::Vec3b(30, 20, 10));
  EXPECT_EQ(d.image.at<cv::Vec3b>(2, 4), cv::Vec3b(0, 255, 0));
  pal.transparency = {255, 128};  // the third colour opaque (absent entries are)
  d = decodePng(writeWithLibpng(pal));
  ASSERT_EQ(d.image.type(), CV_8UC4);
  EXPECT_EQ(d.image.at<cv::Vec4b>(0, 1), cv::Vec4b(0, 255, 0, 128));
  EXPECT_EQ(d.image.at<cv::Vec4b>(1, 0), cv::Vec4b(30, 20, 10, 255));

  PngSpec ga;
  ga.color_type = PNG_COLOR_TYPE_GRAY_ALPHA;
  ga.rows.assign(3, std::vector<png_byte>(10));
  ga.rows[1][4] = 77, ga.rows[1][5] = 9;  // pixel (1, 2): grey 77, alpha 9
  d = decodePng(writeWithLibpng(ga));
  ASSERT_EQ(d.image.type(), CV_8UC4);
  EXPECT_EQ(d.image.at<cv::Vec4b>(1, 2), cv::Vec4b(77, 77, 77, 9));

  PngSpec depth;  // 16-bit grey, interlaced: the values as stored, in the host's order
  depth.bit_depth = 16, depth.interlaced = true;
  depth.rows.assign(3, std::vector<png_byte>(10));
  depth.rows[2][6] = 0x12, depth.rows[2][7] = 0x34;  // pixel (2, 3) = 0x1234
  d = decodePng(writeWithLibpng(depth));
  ASSERT_EQ(d.image.type(), CV_16UC1);
  EXPECT_EQ(d.image.at<uint16_t>(2, 3), 0x1234);
  EXPECT_EQ(d.image.at<uint16_t>(0, 0), 0);
}

TEST(ImageCodecs, SixteenBitDepthPngsKeepEveryValueBothWays) {
  cv::Mat depth = randomImage(CV_16UC1, 1);
  depth.at<uint16_t>(0, 0) = 0, depth.at<uint16_t>(0, 1) = 65535, depth.at<uint16_t>(0, 2) = 1, depth.at<uint16_t>(0, 3) = 256;
  const auto ours = encodePng(depth);
  ASSERT_TRUE(ours);
  EXPECT_TRUE(same(cv::imdecode(bufferOf(*ours), cv::IMREAD_UNCHANGED), depth)) << "written here, read by OpenCV";
  std::vector<uchar> theirs;
  ASSERT_TRUE(cv::imencode(".png", depth, theirs));
  const DecodedImage back = decodePng(bytesOf(theirs));
  EXPECT_TRUE(back.error.empty()) << back.error;
  EXPECT_TRUE(same(back.image, depth)) << "written by OpenCV, read here";
}

TEST(ImageCodecs, ColourPngsKeepOpenCvsChannelOrder) {
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC3}) {
    const cv::Mat img = randomImage(type, unsigned(type) + 2);
    const auto ours = encodePng(img, 6);
    ASSERT_TRUE(ours) << type;
    EXPECT_TRUE(same(cv::imdecode(bufferOf(*ours), cv::IMREAD_UNCHANGED), img)) << type;
    std::vector<uchar> theirs;
    ASSERT_TRUE(cv::imencode(".png", img, theirs));
    EXPECT_TRUE(same(decodePng(bytesOf(theirs)).image, img)) << type;
  }
}

TEST(ImageCodecs, BilevelPngsWidenToEightBits) {
  cv::Mat bw = randomImage(CV_8UC1, 9);
  cv::threshold(bw, bw, 127, 255, cv::THRESH_BINARY);
  std::vector<uchar> one_bit;
  ASSERT_TRUE(cv::imencode(".png", bw, one_bit, {cv::IMWRITE_PNG_BILEVEL, 1}));
  EXPECT_TRUE(same(decodePng(bytesOf(one_bit)).image, bw));
}

TEST(ImageCodecs, JpegsDecodeToTheSamePixelsAsOpenCvAndInBgrOrder) {
  const cv::Mat img = gradient();
  std::vector<uchar> theirs;
  ASSERT_TRUE(cv::imencode(".jpg", img, theirs, {cv::IMWRITE_JPEG_QUALITY, 95}));
  const DecodedImage ours = decodeJpeg(bytesOf(theirs));
  ASSERT_TRUE(ours.error.empty()) << ours.error;
  EXPECT_TRUE(same(ours.image, cv::imdecode(theirs, cv::IMREAD_UNCHANGED)));
  const auto encoded = encodeJpeg(img, 95);
  ASSERT_TRUE(encoded);
  const cv::Mat back = decodeJpeg(*encoded).image;
  EXPECT_TRUE(same(back, cv::imdecode(bufferOf(*encoded), cv::IMREAD_UNCHANGED)));
  ASSERT_EQ(back.type(), CV_8UC3);
  EXPECT_LT(cv::norm(back, img, cv::NORM_INF), 12) << "blue stays blue: the channels are not swapped";
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  const auto grey_jpeg = encodeJpeg(grey);
  ASSERT_TRUE(grey_jpeg);
  EXPECT_EQ(decodeJpeg(*grey_jpeg).image.type(), CV_8UC1);
}

TEST(ImageCodecs, CorruptDataComesBackAsAnErrorNotACrash) {
  const auto png = encodePng(randomImage(CV_16UC1, 3));
  ASSERT_TRUE(png);
  std::string cut = png->substr(0, png->size() / 2);
  DecodedImage d = decodePng(cut);
  EXPECT_TRUE(d.image.empty());
  EXPECT_FALSE(d.error.empty());
  std::string scrambled = *png;
  for (size_t i = 60; i < scrambled.size() - 20; i += 7) scrambled[i] = char(scrambled[i] ^ 0x5a);
  d = decodePng(scrambled);
  EXPECT_TRUE(d.image.empty());
  EXPECT_FALSE(d.error.empty());
  // (A JPEG cut short decodes, grey filled in, as in every libjpeg: image_io.cpp refuses one
  // without its end-of-image marker before decoding.)
  d = decodeJpeg("\xFF\xD8 not really a JPEG");
  EXPECT_TRUE(d.image.empty());
  EXPECT_FALSE(d.error.empty());
  EXPECT_FALSE(encodePng(cv::Mat()));
  EXPECT_FALSE(encodeJpeg(cv::Mat(4, 4, CV_16UC1)));
}
