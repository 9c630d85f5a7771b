#include "facade/io.h"
#include "facade/pcd_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include <unistd.h>

#include <pcl/io/pcd_io.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "facade/errors.h"
#include "facade/pcd_writer.h"
#include "facade/uvd_cloud.h"
#include "test_support.h"

namespace facade {
namespace {

using test::TempDir;

const float kNan = std::numeric_limits<float>::quiet_NaN();

std::string fileBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void putFile(const std::string& path, const std::string& bytes)
{
  std::ofstream(path, std::ios::binary) << bytes;
}

std::vector<std::string> folderEntries(const std::filesystem::path& dir)
{
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Asserts that `call` throws exactly `Error` and that its message names `path`.
template <typename Error, typename Call>
void expectErrorNaming(const Call& call, const std::string& path, const std::string& also = "")
{
  try {
    call();
    ADD_FAILURE() << "no exception for " << path;
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(also), std::string::npos) << message;
  }
}

cv::Mat randomDisparity(cv::Size size, float max_px, unsigned seed)
{
  cv::Mat d(size, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(d, cv::RNG::UNIFORM, 0.5, max_px);
  return d;
}

// Writes `disparity_px` in `encoding`, reads it back and checks every value against the quantisation step.
void expectDisparityRoundTrip(const DisparityEncoding& encoding, float max_px)
{
  TempDir dir;
  const std::string path = dir.file("disparity.png");
  cv::Mat d = randomDisparity({40, 30}, max_px, 7);
  d.at<float>(0, 0) = kNan;
  d.at<float>(0, 1) = 0.0f;
  d.at<float>(0, 2) = -3.0f;
  d.at<float>(0, 3) = std::numeric_limits<float>::infinity();
  writeDisparity(path, d, encoding);

  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  for (int u = 0; u < 4; ++u)
    EXPECT_EQ(raw.at<uint16_t>(0, u), encoding.invalid_value) << "u = " << u;

  const cv::Mat back = readDisparity(path, encoding);
  ASSERT_EQ(back.type(), CV_32FC1);
  ASSERT_EQ(back.size(), d.size());
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u) {
      if (v == 0 && u < 4)
        EXPECT_TRUE(std::isnan(back.at<float>(v, u))) << "u = " << u;
      else
        EXPECT_NEAR(back.at<float>(v, u), d.at<float>(v, u), 0.5 / encoding.disparity_scale + 1e-6);
    }
}

TEST(Io, DisparityRoundTripScale16InvalidZero)
{
  expectDisparityRoundTrip({16.0, 0}, 200.0f);
}

TEST(Io, DisparityRoundTripScale256Invalid65535)
{
  expectDisparityRoundTrip({256.0, 65535}, 250.0f);
}

TEST(Io, ValidDisparityNeverWrittenAsInvalid)
{
  TempDir dir;
  const std::string path = dir.file("d.png");
  cv::Mat d(1, 2, CV_32FC1);
  d.at<float>(0, 0) = 0.01f;              // rounds to raw 0 at scale 16
  d.at<float>(0, 1) = 65535.0f / 256.0f;  // rounds to raw 65535 at scale 256
  writeDisparity(path, d, {16.0, 0});
  const cv::Mat low = readDisparity(path, {16.0, 0});
  EXPECT_FLOAT_EQ(low.at<float>(0, 0), 1.0f / 16.0f);

  d.at<float>(0, 0) = 1.0f;
  writeDisparity(path, d, {256.0, 65535});
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.at<uint16_t>(0, 1), 65534);
  EXPECT_FLOAT_EQ(readDisparity(path, {256.0, 65535}).at<float>(0, 1), 65534.0f / 256.0f);
}

TEST(Io, ReadDisparityTreatsRawZeroAsInvalidWhateverTheMarker)
{
  TempDir dir;
  const std::string path = dir.file("d.png");
  cv::Mat raw = (cv::Mat_<uint16_t>(1, 3) << 0, 65535, 512);
  ASSERT_TRUE(cv::imwrite(path, raw));
  const cv::Mat d = readDisparity(path, {256.0, 65535});
  EXPECT_TRUE(std::isnan(d.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(d.at<float>(0, 1)));
  EXPECT_FLOAT_EQ(d.at<float>(0, 2), 2.0f);
}

TEST(Io, ReadDisparityAccepts8BitPngAnd16BitPgm)
{
  TempDir dir;
  const cv::Mat raw8 = (cv::Mat_<uint8_t>(1, 3) << 0, 16, 200);
  ASSERT_TRUE(cv::imwrite(dir.file("d8.png"), raw8));
  const cv::Mat d8 = readDisparity(dir.file("d8.png"), {16.0, 0});
  EXPECT_TRUE(std::isnan(d8.at<float>(0, 0)));
  EXPECT_FLOAT_EQ(d8.at<float>(0, 1), 1.0f);
  EXPECT_FLOAT_EQ(d8.at<float>(0, 2), 12.5f);

  const cv::Mat raw16 = (cv::Mat_<uint16_t>(1, 3) << 0, 4000, 60000);
  ASSERT_TRUE(cv::imwrite(dir.file("d16.pgm"), raw16));
  const cv::Mat d16 = readDisparity(dir.file("d16.pgm"), {16.0, 0});
  EXPECT_TRUE(std::isnan(d16.at<float>(0, 0)));
  EXPECT_FLOAT_EQ(d16.at<float>(0, 1), 250.0f);
  EXPECT_FLOAT_EQ(d16.at<float>(0, 2), 3750.0f);
}

TEST(Io, WriteDisparityRejectsValuesAbove16Bits)
{
  TempDir dir;
  const std::string path = dir.file("d.png");
  const cv::Mat d(2, 2, CV_32FC1, cv::Scalar(5000.0f));  // 80000 raw units at scale 16
  expectErrorNaming<InputError>([&] { writeDisparity(path, d, {16.0, 0}); }, path, "65535");
  EXPECT_TRUE(folderEntries(dir.path()).empty());
}

TEST(Io, WriteDisparityRejectsNonFloatMap)
{
  TempDir dir;
  const std::string path = dir.file("d.png");
  expectErrorNaming<InputError>([&] { writeDisparity(path, cv::Mat(2, 2, CV_16UC1, cv::Scalar(3))); }, path,
                                "CV_32FC1");
  expectErrorNaming<InputError>([&] { writeDisparity(path, cv::Mat()); }, path, "CV_32FC1");
}

TEST(Io, BadDisparityEncodingIsInputError)
{
  TempDir dir;
  const std::string path = dir.file("d.png");
  const cv::Mat d(2, 2, CV_32FC1, cv::Scalar(1.0f));
  writeDisparity(path, d);
  for (const DisparityEncoding& bad :
       {DisparityEncoding{0.0, 0}, DisparityEncoding{-16.0, 0}, DisparityEncoding{std::nan(""), 0},
        DisparityEncoding{16.0, -1}, DisparityEncoding{16.0, 65536}}) {
    expectErrorNaming<InputError>([&] { readDisparity(path, bad); }, path);
    expectErrorNaming<InputError>([&] { writeDisparity(path, d, bad); }, path);
  }
}

TEST(Io, LabelMapRoundTrip16Bit)
{
  TempDir dir;
  cv::Mat labels(20, 30, CV_16UC1);
  cv::RNG(3).fill(labels, cv::RNG::UNIFORM, 0, 65536);
  writePng(dir.file("facades.png"), labels);
  const cv::Mat back = readLabelMap(dir.file("facades.png"));
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(back != labels), 0);
}

TEST(Io, LabelMapFrom8BitIsWidened)
{
  TempDir dir;
  const cv::Mat labels = (cv::Mat_<uint8_t>(1, 3) << 0, 7, 255);
  writePng(dir.file("facades.png"), labels);
  const cv::Mat back = readLabelMap(dir.file("facades.png"));
  ASSERT_EQ(back.type(), CV_16UC1);
  EXPECT_EQ(back.at<uint16_t>(0, 1), 7);
  EXPECT_EQ(back.at<uint16_t>(0, 2), 255);
}

TEST(Io, ProbabilityMapRoundTrip8Bit)
{
  TempDir dir;
  const std::string path = dir.file("probability.png");
  cv::Mat p(16, 16, CV_32FC1);
  cv::RNG(5).fill(p, cv::RNG::UNIFORM, 0.0, 1.0);
  p.at<float>(0, 0) = 0.0f;
  p.at<float>(0, 1) = 1.0f;
  writeProbabilityMap(path, p);
  ASSERT_EQ(cv::imread(path, cv::IMREAD_UNCHANGED).type(), CV_8UC1);
  const cv::Mat back = readProbabilityMap(path);
  ASSERT_EQ(back.type(), CV_32FC1);
  for (int v = 0; v < p.rows; ++v)
    for (int u = 0; u < p.cols; ++u)
      EXPECT_NEAR(back.at<float>(v, u), p.at<float>(v, u), 0.5 / 255.0 + 1e-6);
  EXPECT_EQ(back.at<float>(0, 0), 0.0f);
  EXPECT_EQ(back.at<float>(0, 1), 1.0f);
}

TEST(Io, ProbabilityMapReads16Bit)
{
  TempDir dir;
  const std::string path = dir.file("probability.png");
  const cv::Mat raw = (cv::Mat_<uint16_t>(1, 3) << 0, 32768, 65535);
  ASSERT_TRUE(cv::imwrite(path, raw));
  const cv::Mat p = readProbabilityMap(path);
  EXPECT_EQ(p.at<float>(0, 0), 0.0f);
  EXPECT_NEAR(p.at<float>(0, 1), 32768.0 / 65535.0, 1e-7);
  EXPECT_EQ(p.at<float>(0, 2), 1.0f);
}

TEST(Io, WriteProbabilityMapRejectsValuesOutsideUnitInterval)
{
  TempDir dir;
  const std::string path = dir.file("probability.png");
  for (float bad : {1.2f, -0.1f, kNan}) {
    cv::Mat p(2, 2, CV_32FC1, cv::Scalar(0.5f));
    p.at<float>(1, 1) = bad;
    expectErrorNaming<InputError>([&] { writeProbabilityMap(path, p); }, path, "(1, 1)");
  }
  EXPECT_TRUE(folderEntries(dir.path()).empty());
}

TEST(Io, GrayFromColourUsesLuma)
{
  TempDir dir;
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {255, 0, 0};
  bgr.at<cv::Vec3b>(0, 1) = {0, 255, 0};
  bgr.at<cv::Vec3b>(0, 2) = {10, 100, 200};
  ASSERT_TRUE(cv::imwrite(dir.file("bgr.png"), bgr));
  const auto luma = [](const cv::Vec3b& p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; };
  const cv::Mat gray = readGrayImage(dir.file("bgr.png"));
  ASSERT_EQ(gray.type(), CV_8UC1);
  for (int u = 0; u < 3; ++u)
    EXPECT_NEAR(gray.at<uint8_t>(0, u), luma(bgr.at<cv::Vec3b>(0, u)), 1.0) << "u = " << u;
}

TEST(Io, GrayFromColourWithAlphaAnd16Bit)
{
  TempDir dir;
  cv::Mat bgra(1, 2, CV_8UC4);
  bgra.at<cv::Vec4b>(0, 0) = {10, 100, 200, 0};
  bgra.at<cv::Vec4b>(0, 1) = {200, 100, 10, 255};
  ASSERT_TRUE(cv::imwrite(dir.file("bgra.png"), bgra));
  const cv::Mat gray = readGrayImage(dir.file("bgra.png"));
  ASSERT_EQ(gray.type(), CV_8UC1);
  EXPECT_NEAR(gray.at<uint8_t>(0, 0), 0.114 * 10 + 0.587 * 100 + 0.299 * 200, 1.0);
  EXPECT_NEAR(gray.at<uint8_t>(0, 1), 0.114 * 200 + 0.587 * 100 + 0.299 * 10, 1.0);

  const cv::Mat gray16 = (cv::Mat_<uint16_t>(1, 4) << 0, 128, 129, 65535);
  ASSERT_TRUE(cv::imwrite(dir.file("gray16.png"), gray16));
  const cv::Mat gray8 = readGrayImage(dir.file("gray16.png"));
  ASSERT_EQ(gray8.type(), CV_8UC1);
  EXPECT_EQ(gray8.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(gray8.at<uint8_t>(0, 1), 0);  // 128 / 257 = 0.498
  EXPECT_EQ(gray8.at<uint8_t>(0, 2), 1);  // 129 / 257 = 0.502
  EXPECT_EQ(gray8.at<uint8_t>(0, 3), 255);
}

TEST(Io, ColourImagesReadAsBgr)
{
  TempDir dir;
  cv::Mat bgra(1, 2, CV_8UC4);
  bgra.at<cv::Vec4b>(0, 0) = {10, 100, 200, 0};
  bgra.at<cv::Vec4b>(0, 1) = {200, 100, 10, 255};
  ASSERT_TRUE(cv::imwrite(dir.file("bgra.png"), bgra));
  const cv::Mat bgr = readColorImage(dir.file("bgra.png"));
  ASSERT_EQ(bgr.type(), CV_8UC3);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(10, 100, 200));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(200, 100, 10));
  const cv::Mat gray16 = (cv::Mat_<uint16_t>(1, 2) << 0, 65535);
  ASSERT_TRUE(cv::imwrite(dir.file("gray16.png"), gray16));
  const cv::Mat replicated = readColorImage(dir.file("gray16.png"));
  ASSERT_EQ(replicated.type(), CV_8UC3);
  EXPECT_EQ(replicated.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 255, 255));
  expectErrorNaming<IoError>([&] { readColorImage(dir.file("none.png")); }, dir.file("none.png"));
}

TEST(Io, GrayAndColourFromOneDecodeAreTheTwoReadersPixels)
{
  // readGrayAndColorImage against readGrayImage and readColorImage on every kind of file they take: 8- and 16-bit,
  // gray, BGR and BGRA (a PPM as well as PNGs); a gray file gives no colour.
  TempDir dir;
  cv::RNG rng(7);
  std::vector<std::pair<std::string, cv::Mat>> files;
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    cv::Mat m(9, 13, type);
    rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
    files.emplace_back(dir.file("t" + std::to_string(type) + ".png"), m);
  }
  cv::Mat ppm(5, 7, CV_8UC3);
  rng.fill(ppm, cv::RNG::UNIFORM, 0, 256);
  files.emplace_back(dir.file("p.ppm"), ppm);
  for (const auto& [path, pixels] : files) {
    ASSERT_TRUE(cv::imwrite(path, pixels)) << path;
    const GrayAndColorImage both = readGrayAndColorImage(path);
    const cv::Mat gray = readGrayImage(path);
    ASSERT_EQ(both.gray.type(), CV_8UC1) << path;
    EXPECT_EQ(cv::countNonZero(both.gray != gray), 0) << path;
    if (pixels.channels() == 1) {
      EXPECT_TRUE(both.color.empty()) << path;
      continue;
    }
    const cv::Mat colour = readColorImage(path);
    ASSERT_EQ(both.color.type(), CV_8UC3) << path;
    cv::Mat differs;
    cv::compare(both.color.reshape(1), colour.reshape(1), differs, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(differs), 0) << path;
  }
  expectErrorNaming<IoError>([&] { readGrayAndColorImage(dir.file("none.png")); }, dir.file("none.png"));
}

TEST(Io, MaskIsBinarised)
{
  TempDir dir;
  const cv::Mat mask = (cv::Mat_<uint8_t>(1, 4) << 0, 1, 128, 255);
  writePng(dir.file("building.png"), mask);
  const cv::Mat back = readMask(dir.file("building.png"));
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(back.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(back.at<uint8_t>(0, 1), 255);
  EXPECT_EQ(back.at<uint8_t>(0, 2), 255);
  EXPECT_EQ(back.at<uint8_t>(0, 3), 255);
}

TEST(Io, SixteenBitMaskIsInputError)
{
  TempDir dir;
  const std::string path = dir.file("building.png");
  writePng(path, cv::Mat(2, 2, CV_16UC1, cv::Scalar(1000)));
  expectErrorNaming<InputError>([&] { readMask(path); }, path, "16-bit");
}

TEST(Io, MissingFileIsIoError)
{
  TempDir dir;
  const std::string path = dir.file("absent.png");
  expectErrorNaming<IoError>([&] { readGrayImage(path); }, path, "file not found");
  expectErrorNaming<IoError>([&] { readDisparity(path); }, path, "file not found");
  expectErrorNaming<IoError>([&] { readLabelMap(path); }, path, "file not found");
  expectErrorNaming<IoError>([&] { readMask(path); }, path, "file not found");
  expectErrorNaming<IoError>([&] { readProbabilityMap(path); }, path, "file not found");
  expectErrorNaming<IoError>([&] { readPcdXYZ(dir.file("absent.pcd")); }, dir.file("absent.pcd"), "file not found");
  expectErrorNaming<IoError>([&] { readPlanesJson(dir.file("absent.json")); }, dir.file("absent.json"),
                             "file not found");
}

TEST(Io, FolderInsteadOfFileIsIoError)
{
  TempDir dir;
  expectErrorNaming<IoError>([&] { readGrayImage(dir.path().string()); }, dir.path().string());
}

// A PNG large enough that its image data spans many bytes, so cutting it lands inside the pixel data.
std::string pngBytes(const TempDir& dir)
{
  cv::Mat image(64, 80, CV_16UC1);
  cv::RNG(11).fill(image, cv::RNG::UNIFORM, 0, 65536);
  writePng(dir.file("full.png"), image);
  return fileBytes(dir.file("full.png"));
}

TEST(Io, PngCutInHalfIsIoError)
{
  TempDir dir;
  const std::string bytes = pngBytes(dir);
  const std::string path = dir.file("half.png");
  putFile(path, bytes.substr(0, bytes.size() / 2));
  expectErrorNaming<IoError>([&] { readDisparity(path); }, path, "cannot decode");
  expectErrorNaming<IoError>([&] { readGrayImage(path); }, path, "cannot decode");
}

TEST(Io, PngCutTo100BytesIsIoError)
{
  TempDir dir;
  const std::string bytes = pngBytes(dir);
  const std::string path = dir.file("head.png");
  putFile(path, bytes.substr(0, 100));
  expectErrorNaming<IoError>([&] { readLabelMap(path); }, path, "cannot decode");
}

TEST(Io, PngWithoutEndChunkIsIoError)
{
  TempDir dir;
  const std::string bytes = pngBytes(dir);
  const std::string path = dir.file("no-iend.png");
  putFile(path, bytes.substr(0, bytes.size() - 12));  // IEND is the last 12 bytes
  expectErrorNaming<IoError>([&] { readDisparity(path); }, path, "cannot decode");
}

TEST(Io, TruncatedPgmIsIoError)
{
  TempDir dir;
  ASSERT_TRUE(cv::imwrite(dir.file("full.pgm"), cv::Mat(40, 40, CV_16UC1, cv::Scalar(1000))));
  const std::string bytes = fileBytes(dir.file("full.pgm"));
  const std::string path = dir.file("half.pgm");
  putFile(path, bytes.substr(0, bytes.size() / 2));
  // Refused before OpenCV's decoder, which would print its own complaint on stderr first.
  testing::internal::CaptureStderr();
  expectErrorNaming<IoError>([&] { readDisparity(path); }, path, "cannot decode");
  ASSERT_TRUE(cv::imwrite(dir.file("full.ppm"), cv::Mat(40, 40, CV_8UC3, cv::Scalar(1, 2, 3))));
  const std::string colour = fileBytes(dir.file("full.ppm"));
  putFile(dir.file("short.ppm"), colour.substr(0, colour.size() - 1));
  expectErrorNaming<IoError>([&] { readColorImage(dir.file("short.ppm")); }, dir.file("short.ppm"), "cannot decode");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(readColorImage(dir.file("full.ppm")).size(), cv::Size(40, 40));
}

TEST(Io, ImageSizeFromTheHeaderAlone)
{
  TempDir dir;
  // Each format OpenCV writes here: the header's size is the image's.
  const cv::Mat gray(37, 53, CV_8UC1, cv::Scalar(9)), colour(37, 53, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const char* name : {"a.png", "a.pgm", "a.ppm", "a.jpg", "a.bmp", "b.png"}) {
    const bool in_colour = std::string(name) == "a.ppm" || std::string(name) == "b.png";
    ASSERT_TRUE(cv::imwrite(dir.file(name), in_colour ? colour : gray)) << name;
    const std::optional<cv::Size> size = readImageSize(dir.file(name));
    ASSERT_TRUE(size.has_value()) << name;
    EXPECT_EQ(*size, cv::Size(53, 37)) << name;
  }
  ASSERT_TRUE(cv::imwrite(dir.file("sixteen.pgm"), cv::Mat(5, 7, CV_16UC1, cv::Scalar(300))));
  EXPECT_EQ(readImageSize(dir.file("sixteen.pgm")), cv::Size(7, 5));
  putFile(dir.file("comment.pgm"), "P5\n# made by hand\n  640 # width\n480\n255\n");
  EXPECT_EQ(readImageSize(dir.file("comment.pgm")), cv::Size(640, 480));
  // Another format, or a header cut short: unknown, not an error.
  putFile(dir.file("text.png"), "not an image\n");
  EXPECT_FALSE(readImageSize(dir.file("text.png")).has_value());
  putFile(dir.file("cut.png"), fileBytes(dir.file("a.png")).substr(0, 20));
  EXPECT_FALSE(readImageSize(dir.file("cut.png")).has_value());
  EXPECT_THROW(readImageSize(dir.file("absent.png")), IoError);
}

TEST(Io, AnImageOverThePixelLimitIsRefusedFromItsHeader)
{
  TempDir dir;
  // A PNG whose header claims 8000×6000 and that holds no pixel data: refused as too large before any decoding.
  std::string png = fileBytes([&] {
    cv::imwrite(dir.file("small.png"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
    return dir.file("small.png");
  }());
  const auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
      png[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (24 - 8 * i)) & 0xFFu);
  };
  put32(16, 8000);
  put32(20, 6000);
  putFile(dir.file("huge.png"), png);
  putFile(dir.file("huge.pgm"), "P5\n8000 6000\n255\n");
  ASSERT_EQ(maxImagePixels(), kDefaultMaxImagePixels);
  for (const char* name : {"huge.png", "huge.pgm"}) {
    expectErrorNaming<InputError>([&] { readGrayImage(dir.file(name)); }, dir.file(name),
                                  "8000x6000 (48000000 px, from its header), more than the limit of 16000000 px");
    expectErrorNaming<InputError>([&] { readDisparity(dir.file(name)); }, dir.file(name), "more than the limit");
  }
  // The limit is the process's: a lower one refuses a real image, after decoding too; 0 lifts it.
  setMaxImagePixels(10);
  expectErrorNaming<InputError>([&] { readGrayImage(dir.file("small.png")); }, dir.file("small.png"),
                                "4x4 (16 px, from its header), more than the limit of 10 px");
  // A format whose header is not read here (TIFF): checked once decoded.
  ASSERT_TRUE(cv::imwrite(dir.file("small.tiff"), cv::Mat(4, 4, CV_8UC1, cv::Scalar(0))));
  EXPECT_FALSE(readImageSize(dir.file("small.tiff")).has_value());
  expectErrorNaming<InputError>([&] { readGrayImage(dir.file("small.tiff")); }, dir.file("small.tiff"),
                                "4x4 (16 px), more than the limit of 10 px");
  setMaxImagePixels(0);
  EXPECT_EQ(readGrayImage(dir.file("small.png")).size(), cv::Size(4, 4));
  setMaxImagePixels(kDefaultMaxImagePixels);
}

TEST(Io, StoredImagesReadAsOpenCvReadsThem)
{
  // PNG and PNM by libfacade's own codec, JPEG, BMP and TIFF by imgcodecs in its plugin: each as cv::imread gives it.
  TempDir dir;
  cv::Mat colour(23, 31, CV_8UC3), sixteen(23, 31, CV_16UC1);
  cv::randu(colour, 0, 256);
  cv::randu(sixteen, 0, 65536);
  for (const char* name : {"c.png", "c.ppm", "c.jpg", "c.bmp", "c.tiff", "s.png", "s.pgm", "s.tiff"}) {
    const bool is_colour = name[0] == 'c';
    ASSERT_TRUE(cv::imwrite(dir.file(name), is_colour ? colour : sixteen)) << name;
    const cv::Mat ours = readStoredImage(dir.file(name)), opencv = cv::imread(dir.file(name), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(ours.type(), opencv.type()) << name;
    EXPECT_EQ(cv::norm(ours, opencv, cv::NORM_INF), 0.0) << name;
  }
  EXPECT_EQ(cv::norm(readStoredImage(dir.file("c.png")), colour, cv::NORM_INF), 0.0);
}

TEST(Io, NonImageAndEmptyFileAreIoError)
{
  TempDir dir;
  putFile(dir.file("text.png"), "not an image\n");
  putFile(dir.file("empty.png"), "");
  expectErrorNaming<IoError>([&] { readGrayImage(dir.file("text.png")); }, dir.file("text.png"), "cannot decode");
  expectErrorNaming<IoError>([&] { readGrayImage(dir.file("empty.png")); }, dir.file("empty.png"), "cannot decode");
}

TEST(Io, ThreeChannelDisparityIsInputError)
{
  TempDir dir;
  const std::string path = dir.file("d.png");
  ASSERT_TRUE(cv::imwrite(path, cv::Mat(4, 4, CV_8UC3, cv::Scalar(1, 2, 3))));
  expectErrorNaming<InputError>([&] { readDisparity(path); }, path, "3 channels");
  expectErrorNaming<InputError>([&] { readLabelMap(path); }, path, "3 channels");
  expectErrorNaming<InputError>([&] { readMask(path); }, path, "3 channels");
  expectErrorNaming<InputError>([&] { readProbabilityMap(path); }, path, "3 channels");
}

TEST(Io, FloatImageIsInputError)
{
  TempDir dir;
  const std::string path = dir.file("d.tiff");
  if (!cv::imwrite(path, cv::Mat(4, 4, CV_32FC1, cv::Scalar(1.5f))))
    GTEST_SKIP() << "this OpenCV cannot write a 32-bit float TIFF";
  expectErrorNaming<InputError>([&] { readDisparity(path); }, path, "32-bit float");
  expectErrorNaming<InputError>([&] { readGrayImage(path); }, path, "32-bit float");
  expectErrorNaming<InputError>([&] { readLabelMap(path); }, path, "32-bit float");
  expectErrorNaming<InputError>([&] { readProbabilityMap(path); }, path, "32-bit float");
}

TEST(Io, RequireSizeNamesBothSizes)
{
  const cv::Mat image(480, 640, CV_8UC1);
  EXPECT_NO_THROW(requireSize(image, {640, 480}, "left.png", "left image"));
  try {
    requireSize(image, {500, 312}, "right.png", "left image");
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "right.png: size 640x480 does not match the left image (500x312)");
  }
}

TEST(Io, WritePngRejectsUnsupportedTypes)
{
  TempDir dir;
  const std::string path = dir.file("out.png");
  expectErrorNaming<InputError>([&] { writePng(path, cv::Mat(2, 2, CV_32FC1, cv::Scalar(0.5))); }, path);
  expectErrorNaming<InputError>([&] { writePng(path, cv::Mat(2, 2, CV_16UC3)); }, path);
  expectErrorNaming<InputError>([&] { writePng(path, cv::Mat()); }, path);
  EXPECT_TRUE(folderEntries(dir.path()).empty());
}

TEST(Io, WriteIntoMissingFolderIsIoError)
{
  TempDir dir;
  const std::string folder = dir.file("absent");
  const cv::Mat image(2, 2, CV_8UC1, cv::Scalar(1));
  const cv::Mat d(2, 2, CV_32FC1, cv::Scalar(1.0f));
  const std::string png = folder + "/out.png";
  expectErrorNaming<IoError>([&] { writePng(png, image); }, png);
  expectErrorNaming<IoError>([&] { writeDisparity(png, d); }, png);
  expectErrorNaming<IoError>([&] { writeProbabilityMap(png, d); }, png);
  expectErrorNaming<IoError>([&] { writeTextFile(folder + "/a.txt", "x"); }, folder + "/a.txt");
  expectErrorNaming<IoError>([&] { writeTimingJson(folder + "/t.json", {}); }, folder + "/t.json");
  expectErrorNaming<IoError>([&] { writePlanesJson(folder + "/p.json", {}); }, folder + "/p.json");
  pcl::PointCloud<pcl::PointXYZ> cloud(2, 2);
  expectErrorNaming<IoError>([&] { writePcd(folder + "/c.pcd", cloud); }, folder + "/c.pcd");
  EXPECT_TRUE(folderEntries(dir.path()).empty());
}

TEST(Io, WriteIntoReadOnlyFolderIsIoError)
{
  // A folder nobody may create files in, root included: sysfs refuses new files to everyone (procfs too).
  for (const char* folder : {"/sys", "/proc"}) {
    if (!std::filesystem::is_directory(folder))
      continue;
    const std::string path = std::string(folder) + "/facade-test-out.png";
    expectErrorNaming<IoError>([&] { writePng(path, cv::Mat(2, 2, CV_8UC1, cv::Scalar(1))); }, path);
    expectErrorNaming<IoError>([&] { writeTextFile(path, "x"); }, path);
    expectErrorNaming<IoError>([&] { writePcd(path, pcl::PointCloud<pcl::PointXYZ>(2, 2)); }, path);
    EXPECT_FALSE(std::filesystem::exists(path));
  }
  // A folder without write permission refuses everyone but root.
  TempDir dir;
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const std::string path = dir.file("out.png");
  const bool root = ::geteuid() == 0;
  if (!root) {
    expectErrorNaming<IoError>([&] { writePng(path, cv::Mat(2, 2, CV_8UC1, cv::Scalar(1))); }, path);
  }
  std::filesystem::permissions(dir.path(), std::filesystem::perms::owner_all);
  if (!root) {
    EXPECT_TRUE(folderEntries(dir.path()).empty());
  }
}

TEST(Io, WriteUnderARegularFileIsIoError)
{
  TempDir dir;
  putFile(dir.file("file"), "x");
  const std::string path = dir.file("file") + "/out.png";
  expectErrorNaming<IoError>([&] { writePng(path, cv::Mat(2, 2, CV_8UC1, cv::Scalar(1))); }, path);
}

// The target is a folder, so the temporary file is written and then the rename fails: it must be removed.
TEST(Io, FailedRenameLeavesNoTemporaryFile)
{
  TempDir dir;
  const std::string target = dir.file("out");
  std::filesystem::create_directory(target);
  expectErrorNaming<IoError>([&] { writePng(target, cv::Mat(2, 2, CV_8UC1, cv::Scalar(1))); }, target);
  expectErrorNaming<IoError>([&] { writeTextFile(target, "content"); }, target);
  expectErrorNaming<IoError>([&] { writePcd(target, pcl::PointCloud<pcl::PointXYZL>(2, 2)); }, target);
  EXPECT_EQ(folderEntries(dir.path()), std::vector<std::string>{"out"});
  EXPECT_TRUE(folderEntries(target).empty());
}

TEST(Io, WriteReplacesExistingFile)
{
  TempDir dir;
  const std::string path = dir.file("a.txt");
  writeTextFile(path, "first version, longer");
  writeTextFile(path, "second");
  EXPECT_EQ(fileBytes(path), "second");
  EXPECT_EQ(folderEntries(dir.path()), std::vector<std::string>{"a.txt"});
}

TEST(Io, OrganisedPcdRoundTrip)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(4, 3);
  for (size_t i = 0; i < cloud.size(); ++i)
    cloud[i] = pcl::PointXYZ(0.5f * i, -1.25f * i, 1e-3f * i);
  cloud.at(2, 1) = pcl::PointXYZ(kNan, kNan, kNan);
  cloud.is_dense = false;
  writePcd(dir.file("cloud.pcd"), cloud);
  const pcl::PointCloud<pcl::PointXYZ> back = readPcdXYZ(dir.file("cloud.pcd"));
  ASSERT_EQ(back.width, 4u);
  ASSERT_EQ(back.height, 3u);
  EXPECT_FALSE(back.is_dense);
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (i == 1 * 4 + 2) {
      EXPECT_TRUE(std::isnan(back[i].x) && std::isnan(back[i].y) && std::isnan(back[i].z));
      continue;
    }
    EXPECT_EQ(back[i].x, cloud[i].x);
    EXPECT_EQ(back[i].y, cloud[i].y);
    EXPECT_EQ(back[i].z, cloud[i].z);
  }
}

TEST(Io, PcdWriterWritesWhatPclWrites)
{
  // The core's writer (pcd_writer.h) against pcl::io::savePCDFileBinary, byte for byte: organised with a NaN point,
  // unorganised, a sensor pose, and the empty cloud's header.
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZL> labelled(5, 3);
  for (std::size_t i = 0; i < labelled.size(); ++i) {
    labelled[i].x = 0.5f * static_cast<float>(i), labelled[i].y = -1.0f / (1.0f + static_cast<float>(i));
    labelled[i].z = 1e-3f * static_cast<float>(i), labelled[i].label = static_cast<std::uint32_t>(i * 7);
  }
  labelled.at(1, 2).x = labelled.at(1, 2).y = labelled.at(1, 2).z = kNan;
  labelled.is_dense = false;
  labelled.sensor_origin_ = Eigen::Vector4f(1.5f, -2.0f, 0.25f, 0.0f);
  labelled.sensor_orientation_ = Eigen::Quaternionf(0.9f, 0.1f, -0.3f, 0.2f).normalized();
  pcl::PointCloud<pcl::PointXYZ> flat;
  for (int i = 0; i < 9; ++i)
    flat.push_back(pcl::PointXYZ(static_cast<float>(i), 2.0f * static_cast<float>(i), -3.5f));
  writePcd(dir.file("ours_l.pcd"), labelled);
  writePcd(dir.file("ours_f.pcd"), flat);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("pcl_l.pcd"), labelled), 0);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("pcl_f.pcd"), flat), 0);
  EXPECT_EQ(fileBytes(dir.file("ours_l.pcd")), fileBytes(dir.file("pcl_l.pcd")));
  EXPECT_EQ(fileBytes(dir.file("ours_f.pcd")), fileBytes(dir.file("pcl_f.pcd")));
  writePcd(dir.file("ours_e.pcd"), pcl::PointCloud<pcl::PointXYZ>());
  pcl::io::savePCDFileBinary(dir.file("pcl_e.pcd"), pcl::PointCloud<pcl::PointXYZ>());  // PCL: the header, -1
  EXPECT_EQ(fileBytes(dir.file("ours_e.pcd")), fileBytes(dir.file("pcl_e.pcd")));
}

TEST(Io, StreamedLabelledPcdWritesWhatPclWrites)
{
  // writePcd(path, cloud, labels), which streams the file row by row, against savePCDFileBinary of the same points
  // as one labelled cloud (the XYZ cloud's sensor pose), byte for byte; then its input checks and a failed write.
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(6, 4);
  cv::Mat labels(4, 6, CV_16UC1);
  pcl::PointCloud<pcl::PointXYZL> labelled(6, 4);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 6; ++u) {
      pcl::PointXYZ& p = cloud.at(u, v);
      p.x = 0.25f * static_cast<float>(u) - 1.0f, p.y = 3.0f / (1.0f + static_cast<float>(v));
      p.z = -0.01f * static_cast<float>(u * v);
      labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>((u + 7 * v) % 5 == 0 ? 0 : 1000 * u + v);
    }
  cloud.at(2, 1).x = cloud.at(2, 1).y = cloud.at(2, 1).z = kNan;
  labels.at<std::uint16_t>(3, 5) = 65535;
  cloud.sensor_origin_ = Eigen::Vector4f(0.5f, 1.0f, -2.0f, 0.0f);
  cloud.sensor_orientation_ = Eigen::Quaternionf(0.8f, -0.2f, 0.1f, 0.3f).normalized();
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 6; ++u) {
      const pcl::PointXYZ& p = cloud.at(u, v);
      pcl::PointXYZL& q = labelled.at(u, v);
      q.x = p.x, q.y = p.y, q.z = p.z;
      q.label = labels.at<std::uint16_t>(v, u);
    }
  labelled.sensor_origin_ = cloud.sensor_origin_;
  labelled.sensor_orientation_ = cloud.sensor_orientation_;
  writePcd(dir.file("streamed.pcd"), cloud, labels);
  ASSERT_EQ(pcl::io::savePCDFileBinary(dir.file("pcl.pcd"), labelled), 0);
  EXPECT_EQ(fileBytes(dir.file("streamed.pcd")), fileBytes(dir.file("pcl.pcd")));
  // The same bytes as the labelled cloud through the other writer (what facade_detect wrote before).
  cloud.sensor_origin_ = Eigen::Vector4f::Zero();
  cloud.sensor_orientation_ = Eigen::Quaternionf::Identity();
  writePcd(dir.file("streamed2.pcd"), cloud, labels);
  writePcd(dir.file("whole.pcd"), labelledCloud(cloud, labels));
  EXPECT_EQ(fileBytes(dir.file("streamed2.pcd")), fileBytes(dir.file("whole.pcd")));

  pcl::PointCloud<pcl::PointXYZ> unorganised;
  unorganised.push_back(pcl::PointXYZ(1.0f, 2.0f, 3.0f));
  const std::string bad = dir.file("bad.pcd");
  expectErrorNaming<InputError>([&] { writePcd(bad, unorganised, cv::Mat(1, 1, CV_16UC1, cv::Scalar(0))); }, bad,
                                "organised");
  expectErrorNaming<InputError>([&] { writePcd(bad, cloud, cv::Mat(4, 5, CV_16UC1, cv::Scalar(0))); }, bad, "labels");
  expectErrorNaming<InputError>([&] { writePcd(bad, cloud, cv::Mat(4, 6, CV_8UC1, cv::Scalar(0))); }, bad, "labels");
  EXPECT_FALSE(std::filesystem::exists(bad));
  const std::string unwritable = dir.file("no-such-folder/c.pcd");
  expectErrorNaming<IoError>([&] { writePcd(unwritable, cloud, labels); }, unwritable);
  EXPECT_FALSE(std::filesystem::exists(unwritable));
}

TEST(Io, LabelledPcdReadsAsXyz)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZL> cloud(2, 1);
  cloud[0].x = 1.0f;
  cloud[0].y = 2.0f;
  cloud[0].z = -3.0f;
  cloud[0].label = 7;
  cloud[1] = cloud[0];
  writePcd(dir.file("cloud.pcd"), cloud);
  const pcl::PointCloud<pcl::PointXYZ> back = readPcdXYZ(dir.file("cloud.pcd"));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].z, -3.0f);
}

TEST(Io, EmptyCloudWritesAndReads)
{
  TempDir dir;
  writePcd(dir.file("cloud.pcd"), pcl::PointCloud<pcl::PointXYZ>());
  EXPECT_TRUE(readPcdXYZ(dir.file("cloud.pcd")).empty());
}

TEST(Io, PcdWithoutXyzIsInputError)
{
  TempDir dir;
  const std::string path = dir.file("intensity.pcd");
  putFile(path,
          "VERSION 0.7\nFIELDS intensity\nSIZE 4\nTYPE F\nCOUNT 1\nWIDTH 2\nHEIGHT 1\n"
          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1\n2\n");
  expectErrorNaming<InputError>([&] { readPcdXYZ(path); }, path, "'x' missing");
}

TEST(Io, PcdWithDoubleXyzIsInputError)
{
  TempDir dir;
  const std::string path = dir.file("double.pcd");
  putFile(path,
          "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n");
  expectErrorNaming<InputError>([&] { readPcdXYZ(path); }, path, "'x' is not a single float32");
}

TEST(Io, TruncatedOrGarbagePcdIsIoError)
{
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(100, 10);
  writePcd(dir.file("full.pcd"), cloud);
  const std::string bytes = fileBytes(dir.file("full.pcd"));
  const std::string half = dir.file("half.pcd");
  putFile(half, bytes.substr(0, bytes.size() / 2));
  expectErrorNaming<IoError>([&] { readPcdXYZ(half); }, half);
  const std::string garbage = dir.file("garbage.pcd");
  putFile(garbage, "this is not a point cloud\n");
  expectErrorNaming<IoError>([&] { readPcdXYZ(garbage); }, garbage);
  // An ASCII body with fewer points than its header says (none at all, too).
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 2\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n";
  for (const std::string& body : {std::string("1 2 3\n"), std::string()}) {
    const std::string short_ascii = dir.file("short.pcd");
    putFile(short_ascii, header + body);
    expectErrorNaming<IoError>([&] { readPcdXYZ(short_ascii); }, short_ascii, "truncated or corrupt");
  }
}

TEST(Io, APcdHeaderClaimingTooManyPointsIsAnInputError)
{
  // A header claiming 2e9 × 2e9 points (PCL said only "no complete header"), or sizes that disagree: named.
  TempDir dir;
  writePcd(dir.file("full.pcd"), pcl::PointCloud<pcl::PointXYZ>(100, 10));
  const std::string bytes = fileBytes(dir.file("full.pcd"));
  const auto edited = [&](const std::string& from, const std::string& to) {
    std::string text = bytes;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  std::string huge = edited("WIDTH 100\nHEIGHT 10\n", "WIDTH 2000000000\nHEIGHT 2000000000\n");
  huge.replace(huge.find("POINTS 1000"), 11, "POINTS 4000000000000000000");
  putFile(dir.file("huge.pcd"), huge);
  expectErrorNaming<InputError>([&] { readPcdXYZ(dir.file("huge.pcd")); }, dir.file("huge.pcd"),
                                "claims WIDTH 2000000000 x HEIGHT 2000000000 points, more than the limit of 16000000");
  putFile(dir.file("disagree.pcd"), edited("POINTS 1000", "POINTS 999"));
  expectErrorNaming<InputError>([&] { readPcdXYZ(dir.file("disagree.pcd")); }, dir.file("disagree.pcd"),
                                "WIDTH x HEIGHT, 100 x 10, is not its POINTS, 999");
  putFile(dir.file("word.pcd"), edited("WIDTH 100", "WIDTH many"));
  expectErrorNaming<InputError>([&] { readPcdXYZ(dir.file("word.pcd")); }, dir.file("word.pcd"),
                                "WIDTH is 'many', not a point count");
  EXPECT_EQ(readPcdXYZ(dir.file("full.pcd")).size(), 1000u);
}

PlanesDocument sampleDocument()
{
  PlanesDocument doc;
  doc.width = 500;
  doc.height = 312;
  doc.encoding = {256.0, 65535};
  doc.depth_scale = 2.5;
  doc.preset = "paper";
  doc.seed = 4294967295u;
  doc.calibration = StereoCalibration{718.856, 0.5371657, 607.1928, 185.2157};

  PlaneRecord full;
  full.id = 1;
  full.plane = Plane(0.1, -1.0 / 3.0, 123456.789012345678);
  full.inliers = 1234;
  full.pixels = 56789;
  full.covariance << 1e-300, 2.5e-9, -3.0, 2.5e-9, 5e-324, 0.7, -3.0, 0.7, 1.0 / 7.0;
  full.residual_rms_px = 0.125;

  PlaneRecord bare;
  bare.id = 2;
  bare.plane = Plane(-2.0e-5, 0.0, 17.25);
  bare.inliers = 0;
  doc.planes = {full, bare};
  return doc;
}

TEST(Io, PlanesJsonRoundTripIsExact)
{
  TempDir dir;
  const PlanesDocument doc = sampleDocument();
  writePlanesJson(dir.file("planes.json"), doc);
  const PlanesDocument back = readPlanesJson(dir.file("planes.json"));

  EXPECT_EQ(back.width, doc.width);
  EXPECT_EQ(back.height, doc.height);
  EXPECT_EQ(back.encoding.disparity_scale, doc.encoding.disparity_scale);
  EXPECT_EQ(back.encoding.invalid_value, doc.encoding.invalid_value);
  EXPECT_EQ(back.depth_scale, doc.depth_scale);
  EXPECT_EQ(back.preset, doc.preset);
  EXPECT_EQ(back.seed, doc.seed);
  ASSERT_TRUE(back.calibration);
  EXPECT_EQ(back.calibration->focal_px, doc.calibration->focal_px);
  EXPECT_EQ(back.calibration->baseline_m, doc.calibration->baseline_m);
  EXPECT_EQ(back.calibration->cx_px, doc.calibration->cx_px);
  EXPECT_EQ(back.calibration->cy_px, doc.calibration->cy_px);
  ASSERT_EQ(back.planes.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const PlaneRecord& a = doc.planes[i];
    const PlaneRecord& b = back.planes[i];
    EXPECT_EQ(b.id, a.id);
    EXPECT_EQ(b.plane.coefficients(), a.plane.coefficients());
    EXPECT_EQ(b.inliers, a.inliers);
    EXPECT_EQ(b.pixels, a.pixels);
    ASSERT_EQ(b.hasCovariance(), a.hasCovariance());
    if (a.hasCovariance()) {
      EXPECT_EQ(b.covariance, a.covariance);
    }
    ASSERT_EQ(std::isnan(b.residual_rms_px), std::isnan(a.residual_rms_px));
    if (!std::isnan(a.residual_rms_px)) {
      EXPECT_EQ(b.residual_rms_px, a.residual_rms_px);
    }
  }
}

TEST(Io, PlanesJsonDerivesTheMetricPlaneFromThePlaneAndTheCalibration)
{
  TempDir dir;
  const PlanesDocument doc = sampleDocument();
  writePlanesJson(dir.file("planes.json"), doc);
  const nlohmann::json file = nlohmann::json::parse(fileBytes(dir.file("planes.json")));
  for (size_t i = 0; i < doc.planes.size(); ++i) {
    const MetricPlane metric = doc.planes[i].plane.metric(*doc.calibration);
    const auto& plane = file["planes"][i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(plane["normal_metric"][k].get<double>(), metric.normal[k]);
      EXPECT_EQ(plane["normal_uvd"][k].get<double>(), doc.planes[i].plane.uvdNormal(doc.depth_scale)[k]);
    }
    EXPECT_EQ(plane["distance_m"].get<double>(), metric.distance_m);
  }
  // A file written before residual_rms_px was part of the format reads with it unknown.
  std::string old = fileBytes(dir.file("planes.json"));
  const std::string field = ",\n      \"residual_rms_px\": 0.125";
  ASSERT_NE(old.find(field), std::string::npos) << old;
  old.erase(old.find(field), field.size());
  putFile(dir.file("old.json"), old);
  EXPECT_TRUE(std::isnan(readPlanesJson(dir.file("old.json")).planes[0].residual_rms_px));
}

TEST(Io, PlanesJsonLayoutAndRepeatableBytes)
{
  TempDir dir;
  const PlanesDocument doc = sampleDocument();
  writePlanesJson(dir.file("a.json"), doc);
  writePlanesJson(dir.file("b.json"), doc);
  writePlanesJson(dir.file("c.json"), readPlanesJson(dir.file("a.json")));
  const std::string text = fileBytes(dir.file("a.json"));
  EXPECT_EQ(fileBytes(dir.file("b.json")), text);
  EXPECT_EQ(fileBytes(dir.file("c.json")), text);

  EXPECT_EQ(text.rfind("{\n  \"format\": \"facade-planes/1\",\n  \"width\": 500,\n", 0), 0u) << text;
  EXPECT_EQ(text.back(), '\n');
  size_t previous = 0;
  for (const char* key : {"\"format\"",
                          "\"width\"",
                          "\"height\"",
                          "\"disparity_scale\"",
                          "\"invalid_value\"",
                          "\"depth_scale\"",
                          "\"preset\"",
                          "\"seed\"",
                          "\"calibration\"",
                          "\"f\"",
                          "\"B\"",
                          "\"cx\"",
                          "\"cy\"",
                          "\"planes\"",
                          "\"id\"",
                          "\"disparity_plane\"",
                          "\"normal_uvd\"",
                          "\"inliers\"",
                          "\"pixels\"",
                          "\"normal_metric\"",
                          "\"distance_m\"",
                          "\"covariance\"",
                          "\"residual_rms_px\""}) {
    const size_t at = text.find(key, previous);
    ASSERT_NE(at, std::string::npos) << key << " missing or out of order in\n" << text;
    previous = at;
  }
  EXPECT_NE(text.find("\"pixels\": null"), std::string::npos);
  EXPECT_NE(text.find("\"covariance\": null"), std::string::npos);
  EXPECT_NE(text.find("\"residual_rms_px\": null"), std::string::npos);
}

TEST(Io, PlanesJsonWithoutCalibration)
{
  TempDir dir;
  PlanesDocument doc = sampleDocument();
  doc.calibration.reset();
  doc.planes.resize(1);
  writePlanesJson(dir.file("planes.json"), doc);
  const std::string text = fileBytes(dir.file("planes.json"));
  EXPECT_NE(text.find("\"calibration\": null"), std::string::npos);
  EXPECT_NE(text.find("\"normal_metric\": null"), std::string::npos);
  EXPECT_NE(text.find("\"distance_m\": null"), std::string::npos);
  const PlanesDocument back = readPlanesJson(dir.file("planes.json"));
  EXPECT_FALSE(back.calibration);
  ASSERT_EQ(back.planes.size(), 1u);
}

TEST(Io, WritePlanesJsonRejectsNonFiniteNumbers)
{
  TempDir dir;
  const std::string path = dir.file("planes.json");
  PlanesDocument doc = sampleDocument();
  doc.planes[1].plane = Plane(0.0, std::nan(""), 1.0);
  expectErrorNaming<InputError>([&] { writePlanesJson(path, doc); }, path, "planes[1].disparity_plane");
  EXPECT_TRUE(folderEntries(dir.path()).empty());
}

// Each case replaces one piece of a valid planes.json; the error must name the file and the field.
TEST(Io, MalformedPlanesJsonIsInputError)
{
  TempDir dir;
  writePlanesJson(dir.file("good.json"), sampleDocument());
  const std::string good = fileBytes(dir.file("good.json"));
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const struct
  {
    std::string text;
    std::string field;
  } cases[] = {
      {"{ \"format\": ", "not valid JSON"},
      {"[1, 2, 3]\n", "'format'"},
      {replaced("facade-planes/1", "facade-dataset/1"), "facade-dataset/1"},
      {replaced("\"width\": 500", "\"width\": \"500\""), "'width'"},
      {replaced("\"height\": 312", "\"height\": -1"), "'height'"},
      {replaced("\"seed\"", "\"seeds\""), "'seed'"},
      {replaced("\"invalid_value\": 65535", "\"invalid_value\": 70000"), "'invalid_value'"},
      {replaced("\"disparity_scale\": 256.0", "\"disparity_scale\": 0"), "'disparity_scale'"},
      {replaced("\"f\": 718.856", "\"f\": null"), "'calibration.f'"},
      {replaced("\"planes\": [", "\"planes\": 3, \"unused\": ["), "'planes'"},
      {replaced("\"disparity_plane\": [\n        -2e-05,", "\"disparity_plane\": [\n"),
       "'planes[1].disparity_plane' missing or not an array of 3 numbers"},
      {replaced("\"inliers\": 1234", "\"inliers\": 12.5"), "'planes[0].inliers'"},
      {replaced("\"distance_m\": ", "\"distance_m\": null, \"was\": "), "'planes[0].distance_m'"},
      {replaced("\"residual_rms_px\": 0.125", "\"residual_rms_px\": -1"), "'planes[0].residual_rms_px'"},
      {replaced("\"covariance\": [", "\"covariance\": [[1, 2, 3],"), "'planes[0].covariance'"},
  };
  for (size_t i = 0; i < std::size(cases); ++i) {
    const std::string path = dir.file("bad" + std::to_string(i) + ".json");
    putFile(path, cases[i].text);
    expectErrorNaming<InputError>([&] { readPlanesJson(path); }, path, cases[i].field);
  }
}

TEST(Io, TimingJsonLayout)
{
  TempDir dir;
  const std::string path = dir.file("timing.json");
  writeTimingJson(path, {{"stereo", 12.5}, {"lift", 0.25}, {"aggregation", 3.0}});
  EXPECT_EQ(fileBytes(path),
            "{\n  \"format\": \"facade-timing/1\",\n  \"stages_ms\": {\n    \"stereo\": 12.5,\n    \"lift\": 0.25,\n"
            "    \"aggregation\": 3.0\n  }\n}\n");
  expectErrorNaming<InputError>([&] { writeTimingJson(path, {{"a", 1.0}, {"a", 2.0}}); }, path, "'a'");
}

}  // namespace
}  // namespace facade
