#include "facade/stereo.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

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

TEST(StereoMatcher, RecoversConstantDisparityWithDefaults)
{
  const Pair pair = shiftedPair({320, 120}, kShiftPx);
  const cv::Mat d = StereoMatcher().compute(pair.left, pair.right);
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
  StereoMatcher::Options options;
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
  StereoMatcher::Options options;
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
  const BandStats s = stats(StereoMatcher().compute(pair.left, pair.right), 144);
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

TEST(StereoMatcher, ColourAndSixteenBitRejected)
{
  const cv::Mat gray(40, 200, CV_8UC1, cv::Scalar(1));
  expectInputError([&] { StereoMatcher().compute(cv::Mat(40, 200, CV_8UC3), gray); }, "CV_8UC3");
  expectInputError([&] { StereoMatcher().compute(gray, cv::Mat(40, 200, CV_16UC1)); }, "CV_16UC1");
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
  expectInputError(withOptions([](auto& o) { o.num_disparities = 208; }), "no matchable column");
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
