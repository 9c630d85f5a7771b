// The image codec of libfacade (private header src/image_codec.h) against OpenCV's imgcodecs, which it replaces for
// PNG and PBM / PGM / PPM: every layout decodes to the Mat cv::imdecode(IMREAD_UNCHANGED) gives, and PNGs are
// written byte for byte as cv::imencode writes them. PNG layouts OpenCV does not write (palette, gray + alpha,
// 1-4 bit gray, Adam7) are written here with libpng.

#include <csetjmp>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../src/image_codec.h"

namespace {

cv::Mat randomImage(int rows, int cols, int type, unsigned seed)
{
  cv::Mat image(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
  return image;
}

std::string bytesOf(const std::vector<unsigned char>& v)
{
  return std::string(v.begin(), v.end());
}

void expectSameMat(const cv::Mat& ours, const cv::Mat& opencv)
{
  ASSERT_FALSE(opencv.empty());
  ASSERT_EQ(ours.type(), opencv.type());
  ASSERT_EQ(ours.size(), opencv.size());
  EXPECT_EQ(cv::norm(ours, opencv, cv::NORM_INF), 0.0) << "ours\n" << ours << "\nOpenCV's\n" << opencv;
}

/// A PNG of \p width × \p height written by libpng with the given layout; rows filled by \p fill(row, bytes).
std::string writeWithLibpng(int width, int height, int bit_depth, int colour, bool interlaced,
                            const std::vector<png_color>& palette, const std::vector<png_byte>& trns,
                            const std::vector<std::vector<png_byte>>& rows)
{
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png)))
    throw std::runtime_error("libpng failed writing the test image");
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      [](png_structp) {});
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth, colour,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (!palette.empty())
    png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
  if (!trns.empty())
    png_set_tRNS(png, info, trns.data(), static_cast<int>(trns.size()), nullptr);
  png_write_info(png, info);
  std::vector<png_bytep> pointers;
  for (const auto& row : rows)
    pointers.push_back(const_cast<png_bytep>(row.data()));
  png_write_image(png, pointers.data());
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::vector<std::vector<png_byte>> randomRows(int height, std::size_t bytes, int max_value, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, max_value);
  std::vector<std::vector<png_byte>> rows(static_cast<std::size_t>(height), std::vector<png_byte>(bytes));
  for (auto& row : rows)
    for (png_byte& b : row)
      b = static_cast<png_byte>(value(rng));
  return rows;
}

cv::Mat opencvDecode(const std::string& bytes)
{
  return cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())),
                      cv::IMREAD_UNCHANGED);
}

TEST(ImageCodec, WritesPngAsOpenCvDoes)
{
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC4, CV_16UC4}) {
    const cv::Mat image = randomImage(37, 53, type, static_cast<unsigned>(type));
    std::vector<unsigned char> opencv;
    ASSERT_TRUE(cv::imencode(".png", image, opencv));
    const std::vector<unsigned char> ours = facade::detail::encodePng(image);
    EXPECT_EQ(ours, opencv) << "type " << type;
    expectSameMat(facade::detail::decodePng(bytesOf(ours)), image);
  }
  // A view into a larger image (rows not contiguous) is written as its own pixels.
  const cv::Mat big = randomImage(40, 60, CV_8UC3, 9);
  const cv::Mat roi = big(cv::Rect(5, 7, 31, 20));
  expectSameMat(facade::detail::decodePng(bytesOf(facade::detail::encodePng(roi))), roi);
  EXPECT_THROW(facade::detail::encodePng(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0))), std::runtime_error);
  EXPECT_THROW(facade::detail::encodePng(cv::Mat(4, 4, CV_8UC2, cv::Scalar(0))), std::runtime_error);
  EXPECT_THROW(facade::detail::encodePng(cv::Mat()), std::runtime_error);
}

TEST(ImageCodec, ReadsEveryPngLayoutAsOpenCvDoes)
{
  const int w = 29, h = 17;
  std::vector<std::string> files;
  for (const int depth : {1, 2, 4, 8, 16})  // gray
    files.push_back(writeWithLibpng(w, h, depth, PNG_COLOR_TYPE_GRAY, false, {}, {},
                                    randomRows(h, (static_cast<std::size_t>(w) * depth + 7) / 8, 255, 1)));
  files.push_back(writeWithLibpng(w, h, 8, PNG_COLOR_TYPE_GRAY_ALPHA, false, {}, {}, randomRows(h, 2 * w, 255, 2)));
  files.push_back(writeWithLibpng(w, h, 16, PNG_COLOR_TYPE_GRAY_ALPHA, false, {}, {}, randomRows(h, 4 * w, 255, 3)));
  files.push_back(writeWithLibpng(w, h, 8, PNG_COLOR_TYPE_RGB, true, {}, {}, randomRows(h, 3 * w, 255, 4)));
  files.push_back(writeWithLibpng(w, h, 16, PNG_COLOR_TYPE_RGB_ALPHA, true, {}, {}, randomRows(h, 8 * w, 255, 5)));
  std::vector<png_color> palette;
  for (int i = 0; i < 16; ++i)
    palette.push_back({static_cast<png_byte>(i * 16), static_cast<png_byte>(255 - i * 9), static_cast<png_byte>(i)});
  files.push_back(writeWithLibpng(w, h, 4, PNG_COLOR_TYPE_PALETTE, false, palette, {},
                                  randomRows(h, (static_cast<std::size_t>(w) * 4 + 7) / 8, 255, 6)));
  files.push_back(writeWithLibpng(w, h, 8, PNG_COLOR_TYPE_PALETTE, false, palette, {0, 128, 255},
                                  randomRows(h, static_cast<std::size_t>(w), 15, 7)));
  for (std::size_t i = 0; i < files.size(); ++i) {
    SCOPED_TRACE("layout " + std::to_string(i));
    expectSameMat(facade::detail::decodePng(files[i]), opencvDecode(files[i]));
  }
}

TEST(ImageCodec, RefusesBrokenPngs)
{
  const std::vector<unsigned char> good = facade::detail::encodePng(randomImage(20, 30, CV_8UC3, 3));
  const std::string bytes = bytesOf(good);
  for (const std::size_t cut : {std::size_t{8}, std::size_t{20}, std::size_t{40}, bytes.size() / 2, bytes.size() - 4})
    EXPECT_THROW(facade::detail::decodePng(bytes.substr(0, cut)), std::runtime_error) << cut;
  std::string flipped = bytes;
  flipped[bytes.size() / 2] = static_cast<char>(flipped[bytes.size() / 2] ^ 0x55);  // the image data's CRC fails
  EXPECT_THROW(facade::detail::decodePng(flipped), std::runtime_error);
  EXPECT_THROW(facade::detail::decodePng("not a png at all"), std::runtime_error);
}

TEST(ImageCodec, ReadsPnmAsOpenCvDoes)
{
  std::vector<std::string> files;
  for (const int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3})
    for (const int binary : {1, 0}) {
      std::vector<unsigned char> encoded;
      const cv::Mat image = randomImage(13, 21, type, static_cast<unsigned>(type + binary));
      ASSERT_TRUE(
          cv::imencode(CV_MAT_CN(type) == 1 ? ".pgm" : ".ppm", image, encoded, {cv::IMWRITE_PXM_BINARY, binary}));
      files.push_back(bytesOf(encoded));
    }
  for (const int binary : {1, 0}) {
    std::vector<unsigned char> encoded;
    const cv::Mat bits = randomImage(11, 19, CV_8UC1, 5) > 127;
    ASSERT_TRUE(cv::imencode(".pbm", bits, encoded, {cv::IMWRITE_PXM_BINARY, binary}));
    files.push_back(bytesOf(encoded));
  }
  files.push_back("P5\n# a comment\n3 2\n1000\n" + std::string("\x00\x01\x03\xe8\x01\x00\x02\x00\x00\x10\x03\xe7", 12));
  files.push_back("P2 3 2 100 0 50 100 7 99 1\n");
  files.push_back("P1\n4 2\n0101\n1 1 0 0\n");
  files.push_back("P5 2 2 200\n\x01\x02\x03\x04");
  files.push_back("P2 3 1 1000 500 1000 7\n");
  files.push_back("P3 2 1 100 10 20 30 40 50 60\n");
  for (std::size_t i = 0; i < files.size(); ++i) {
    SCOPED_TRACE("file " + std::to_string(i));
    expectSameMat(facade::detail::decodePnm(files[i]), opencvDecode(files[i]));
  }
  for (const std::string& bad :
       {std::string("P5 4 4 255\nabc"), std::string("P5 4 4 70000\n"), std::string("P2 2 1 9 1"),
        std::string("P6 0 3 255\n"), std::string("P5 4"), std::string("P1 3 1 0 1 2")})
    EXPECT_THROW(facade::detail::decodePnm(bad), std::runtime_error) << bad;
}

}  // namespace
