#include "facade/stereo.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/calibration.h"
#include "facade/errors.h"

namespace facade {
namespace {

constexpr int kShiftPx = 12;

// A rectified pair of a fronto-parallel textured plane at disparity `shift_px`: left(u) = right(u - shift_px).
struct Pair
{
  cv::Mat left;
  cv::Mat right;
};

Pair shiftedPair(cv::Size size, int shift_px, unsigned seed = 1)
{
  cv::Mat texture(size.height, size.width + shift_px, CV_8UC1);
  cv::RNG(seed).fill(texture, cv::RNG::UNIFORM, 0, 256);
  return {texture.colRange(0, size.width).clone(), texture.colRange(shift_px, shift_px + size.width).clone()};
}

struct BandStats
{
  int band_finite = 0;          // finite values left of first_matchable_u (must be 0)
  double median_px = NAN;       // over the finite values right of it
  double valid_fraction = 0.0;  // of the pixels right of it
  float min_px = INFINITY;
};

BandStats stats(const cv::Mat& disparity_px, int first_matchable_u)
{
  BandStats s;
  std::vector<float> values;
  for (int v = 0; v < disparity_px.rows; ++v)
    for (int u = 0; u < disparity_px.cols; ++u) {
      const float d = disparity_px.at<float>(v, u);
      if (u < first_matchable_u) {
        s.band_finite += std::isfinite(d) ? 1 : 0;
      } else if (std::isfinite(d)) {
        values.push_back(d);
        s.min_px = std::min(s.min_px, d);
      }
    }
  if (values.empty())
    return s;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  s.median_px = values[values.size() / 2];
  s.valid_fraction = static_cast<double>(values.size()) / ((disparity_px.cols - first_matchable_u) * disparity_px.rows);
  return s;
}

TEST(StereoMatcher, RecoversConstantDisparityWithoutBandMatching)
{
  const Pair pair = shiftedPair({320, 120}, kShiftPx);
  const cv::Mat d = StereoMatcher(StereoMatcher::Options::plainSgbm()).compute(pair.left, pair.right);
  ASSERT_EQ(d.type(), CV_32FC1);
  ASSERT_EQ(d.size(), pair.left.size());
  const BandStats s = stats(d, 64);  // num_disparities from the width: 64 at 320 px
  EXPECT_EQ(s.band_finite, 0);
  EXPECT_NEAR(s.median_px, kShiftPx, 0.25);
  EXPECT_GT(s.valid_fraction, 0.9);
  EXPECT_GT(s.min_px, 0.0f);
}

TEST(StereoMatcher, InvalidBandFollowsMinAndNumDisparities)
{
  StereoMatcher::Options options = StereoMatcher::Options::plainSgbm();
  options.min_disparity = 4;
  options.num_disparities = 32;
  const Pair pair = shiftedPair({200, 80}, kShiftPx, 2);
  const BandStats s = stats(StereoMatcher(options).compute(pair.left, pair.right), 36);
  EXPECT_EQ(s.band_finite, 0);
  EXPECT_NEAR(s.median_px, kShiftPx, 0.25);
  EXPECT_GT(s.valid_fraction, 0.9);
}

TEST(StereoMatcher, FullDpModeRecoversConstantDisparity)
{
  StereoMatcher::Options options = StereoMatcher::Options::plainSgbm();
  options.full_dp = true;
  options.num_disparities = 32;
  options.block_size = 3;
  const Pair pair = shiftedPair({160, 80}, kShiftPx, 3);
  const BandStats s = stats(StereoMatcher(options).compute(pair.left, pair.right), 32);
  EXPECT_EQ(s.band_finite, 0);
  EXPECT_NEAR(s.median_px, kShiftPx, 0.25);
  EXPECT_GT(s.valid_fraction, 0.9);
}

TEST(StereoMatcher, DefaultNumDisparitiesGrowsWithWidth)
{
  // 1040 / 8 = 130, rounded up to 144: the band is 144 columns wide.
  const Pair pair = shiftedPair({1040, 24}, kShiftPx, 4);
  const BandStats s = stats(StereoMatcher(StereoMatcher::Options::plainSgbm()).compute(pair.left, pair.right), 144);
  EXPECT_EQ(s.band_finite, 0);
  EXPECT_NEAR(s.median_px, kShiftPx, 0.25);
  EXPECT_GT(s.valid_fraction, 0.9);
}

template <typename Call>
void expectInputError(const Call& call, const std::string& fragment)
{
  try {
    call();
    ADD_FAILURE() << "no exception, expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(StereoMatcher, EmptyImagesRejected)
{
  const Pair pair = shiftedPair({64, 32}, 4);
  expectInputError([&] { StereoMatcher().compute(cv::Mat(), pair.right); }, "left image is empty");
  expectInputError([&] { StereoMatcher().compute(pair.left, cv::Mat()); }, "right image is empty");
}

TEST(StereoMatcher, MismatchedSizesRejected)
{
  const Pair pair = shiftedPair({200, 40}, 4);
  expectInputError([&] { StereoMatcher().compute(pair.left, pair.right.rowRange(0, 30)); }, "200x30");
}

TEST(StereoMatcher, SixteenBitAndMixedPairsRejected)
{
  const cv::Mat gray(40, 200, CV_8UC1, cv::Scalar(1));
  expectInputError([&] { StereoMatcher().compute(cv::Mat(40, 200, CV_8UC3), gray); }, "both gray or both colour");
  expectInputError([&] { StereoMatcher().compute(gray, cv::Mat(40, 200, CV_16UC1)); }, "CV_16UC1");
}

TEST(StereoMatcher, ColourPairIsMatchedOnItsGrayConversion)
{
  const Pair pair = shiftedPair({320, 60}, kShiftPx, 5);
  cv::Mat left_colour, right_colour;
  cv::merge(std::vector<cv::Mat>{pair.left, pair.left, pair.left}, left_colour);
  cv::merge(std::vector<cv::Mat>{pair.right, pair.right, pair.right}, right_colour);
  const cv::Mat from_gray = StereoMatcher().compute(pair.left, pair.right);
  const cv::Mat from_colour = StereoMatcher().compute(left_colour, right_colour);
  ASSERT_EQ(from_colour.size(), from_gray.size());
  // Equal channels convert back to the same gray image: the same disparity, NaN for NaN.
  EXPECT_EQ(cv::countNonZero(from_gray == from_colour), cv::countNonZero(from_gray == from_gray));
  EXPECT_EQ(cv::countNonZero(from_colour != from_colour), cv::countNonZero(from_gray != from_gray));
}

TEST(StereoMatcher, LeftBandIsMatchedWhereTheMatchIsInsideTheRightImage)
{
  // 64 disparities at 320 px: without band matching columns 0-63 are NaN; with it, the columns u >= shift, whose
  // match u - shift lies inside the right image, get the shift.
  const Pair pair = shiftedPair({320, 120}, kShiftPx, 6);
  const cv::Mat d = StereoMatcher().compute(pair.left, pair.right);
  std::vector<float> band;
  int band_pixels = 0;
  for (int v = 0; v < d.rows; ++v)
    for (int u = kShiftPx + 3; u < 64; ++u, ++band_pixels)  // block_size 5: the window must fit inside too
      if (std::isfinite(d.at<float>(v, u)))
        band.push_back(d.at<float>(v, u));
  ASSERT_GT(band.size(), 0.9 * band_pixels);
  std::nth_element(band.begin(), band.begin() + band.size() / 2, band.end());
  EXPECT_NEAR(band[band.size() / 2], kShiftPx, 0.25);
  const BandStats rest = stats(d, 64);
  EXPECT_NEAR(rest.median_px, kShiftPx, 0.25);
  EXPECT_GT(rest.valid_fraction, 0.9);
}

TEST(StereoMatcher, UntexturedPixelsAreInvalid)
{
  // A flat block in both images (saturated sky): SGBM would fill it from its borders; the texture gate drops it.
  Pair pair = shiftedPair({320, 120}, kShiftPx, 7);
  const cv::Rect flat_left(150, 30, 80, 60);
  pair.left(flat_left).setTo(255);
  pair.right(flat_left - cv::Point(kShiftPx, 0)).setTo(255);
  const cv::Mat gated = StereoMatcher().compute(pair.left, pair.right);
  StereoMatcher::Options ungated_options;
  ungated_options.min_texture = 0.0;
  const cv::Mat ungated = StereoMatcher(ungated_options).compute(pair.left, pair.right);
  const cv::Rect inner(flat_left.x + 3, flat_left.y + 3, flat_left.width - 6, flat_left.height - 6);
  EXPECT_EQ(cv::countNonZero(gated(inner) == gated(inner)), 0);  // every pixel NaN
  EXPECT_GT(cv::countNonZero(ungated(inner) == ungated(inner)), 0);
  // Outside the block (and its window's reach) the two agree.
  cv::Mat outside(gated.size(), CV_8UC1, cv::Scalar(255));
  outside(cv::Rect(flat_left.x - 10, flat_left.y - 10, flat_left.width + 20, flat_left.height + 20)).setTo(0);
  cv::Mat differ = (gated != ungated) & (gated == gated) & outside;
  EXPECT_EQ(cv::countNonZero(differ), 0);
}

TEST(StereoMatcher, SearchRangeFollowsTheNearestDepth)
{
  const StereoCalibration kitti{721.5377, 0.5327, 609.5593, 172.854};  // f·B = 384.4 px·m
  EXPECT_EQ(StereoMatcher::Options::forCalibration(kitti).num_disparities, 144);       // 128.1 px at 3 m
  EXPECT_EQ(StereoMatcher::Options::forCalibration(kitti, 8.5).num_disparities, 48);   // 45.2 px
  EXPECT_EQ(StereoMatcher::Options::forCalibration(kitti, 50.0).num_disparities, 32);  // at least 32
  const StereoCalibration paper{412.6, 0.14, 255.9, 155.8};
  EXPECT_EQ(StereoMatcher::Options::forCalibration(paper, 1.0).num_disparities, 64);  // 57.8 px
  expectInputError([&] { StereoMatcher::Options::forCalibration(kitti, 0.0); }, "nearest_depth_m");
  expectInputError([&] { StereoMatcher::Options::forCalibration(StereoCalibration{}, 3.0); }, "forCalibration");
}

TEST(StereoMatcher, BadOptionsRejected)
{
  const Pair pair = shiftedPair({200, 40}, 4);
  const auto withOptions = [&](auto change) {
    StereoMatcher::Options options;
    change(options);
    return [options, &pair] { StereoMatcher(options).compute(pair.left, pair.right); };
  };
  expectInputError(withOptions([](auto& o) { o.num_disparities = 20; }), "num_disparities");
  expectInputError(withOptions([](auto& o) { o.num_disparities = -16; }), "num_disparities");
  expectInputError(withOptions([](auto& o) {
                     o.num_disparities = 208;
                     o.match_left_band = false;
                   }),
                   "no matchable column");
  expectInputError(withOptions([](auto& o) { o.min_texture = -1.0; }), "min_texture");
  expectInputError(withOptions([](auto& o) { o.texture_window_px = 4; }), "texture_window_px");
  expectInputError(withOptions([](auto& o) { o.block_size = 4; }), "block_size");
  expectInputError(withOptions([](auto& o) { o.block_size = 13; }), "block_size");
  expectInputError(withOptions([](auto& o) { o.block_size = 0; }), "block_size");
  expectInputError(withOptions([](auto& o) {
                     o.p1 = 100;
                     o.p2 = 50;
                   }),
                   "p2");
}

}  // namespace
}  // namespace facade
