#include "facade/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"

namespace facade {
namespace {

// A horizontal gray ramp, so that "unchanged gray" is checked on many different values.
cv::Mat ramp(cv::Size size)
{
  cv::Mat gray(size, CV_8UC1);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u)
      gray.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>((3 * u + 7 * v) % 256);
  return gray;
}

// The HSV hue in degrees, 0..360 (computed here: the palette must not be checked by the code that makes it).
double hueDeg(const cv::Scalar& bgr)
{
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b});
  if (hi - lo <= 0.0)
    return 0.0;
  double h = 0.0;
  if (hi == r)
    h = 60.0 * (g - b) / (hi - lo);
  else if (hi == g)
    h = 60.0 * (2.0 + (b - r) / (hi - lo));
  else
    h = 60.0 * (4.0 + (r - g) / (hi - lo));
  return h < 0.0 ? h + 360.0 : h;
}

double colourDistance(const cv::Vec3b& a, const cv::Vec3b& b)
{
  return cv::norm(cv::Vec3d(a[0], a[1], a[2]) - cv::Vec3d(b[0], b[1], b[2]));
}

void expectInputError(const std::function<void()>& call, const std::string& fragment)
{
  try {
    call();
    ADD_FAILURE() << "no facade::InputError; expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Overlay, SizeAndType)
{
  const cv::Mat gray = ramp({37, 21});
  cv::Mat labels(gray.size(), CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(5, 5, 10, 8)).setTo(3);
  const cv::Mat out = renderLabelOverlay(gray, labels);
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.size(), gray.size());
}

TEST(Overlay, LabelZeroKeepsGrayExactly)
{
  const cv::Mat gray = ramp({64, 48});
  cv::Mat labels(gray.size(), CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(10, 10, 20, 20)).setTo(1);
  labels(cv::Rect(30, 10, 20, 20)).setTo(7);
  const cv::Mat out = renderLabelOverlay(gray, labels, 0.8);
  int zero_pixels = 0;
  for (int v = 0; v < gray.rows; ++v)
    for (int u = 0; u < gray.cols; ++u) {
      if (labels.at<std::uint16_t>(v, u) != 0)
        continue;
      ++zero_pixels;
      const std::uint8_t g = gray.at<std::uint8_t>(v, u);
      ASSERT_EQ(out.at<cv::Vec3b>(v, u), cv::Vec3b(g, g, g)) << "at (" << u << ", " << v << ")";
    }
  EXPECT_GT(zero_pixels, 0);
}

TEST(Overlay, InteriorIsTheBlendOfGrayAndLabelColour)
{
  const double alpha = 0.45;
  const cv::Mat gray = ramp({40, 30});
  cv::Mat labels(gray.size(), CV_16UC1, cv::Scalar(5));
  const cv::Mat out = renderLabelOverlay(gray, labels, alpha);
  const cv::Scalar colour = labelColour(5);
  // The whole frame is one label: no pixel has a smaller neighbour, so every pixel is interior.
  for (int v = 0; v < gray.rows; ++v)
    for (int u = 0; u < gray.cols; ++u)
      for (int ch = 0; ch < 3; ++ch) {
        const double expected = (1.0 - alpha) * gray.at<std::uint8_t>(v, u) + alpha * colour[ch];
        ASSERT_NEAR(out.at<cv::Vec3b>(v, u)[ch], expected, 0.5 + 1e-9) << "at (" << u << ", " << v << ")";
      }
  // alpha = 0 leaves a single-label frame gray, alpha = 1 paints it in the label colour.
  const cv::Mat plain = renderLabelOverlay(gray, labels, 0.0);
  const cv::Mat full = renderLabelOverlay(gray, labels, 1.0);
  const std::uint8_t g = gray.at<std::uint8_t>(3, 4);
  EXPECT_EQ(plain.at<cv::Vec3b>(3, 4), cv::Vec3b(g, g, g));
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(full.at<cv::Vec3b>(3, 4)[ch], colour[ch], 0.5);
}

TEST(Overlay, PaletteIsFixedSaturatedAndWellSeparated)
{
  for (int k = 1; k <= 20; ++k) {
    const cv::Scalar c = labelColour(k);
    EXPECT_EQ(c, labelColour(k)) << "label " << k;
    const double hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
    EXPECT_GT(hi, 150.0) << "label " << k << " is too dark";
    EXPECT_GT((hi - lo) / hi, 0.85) << "label " << k << " is not saturated";
  }
  EXPECT_NEAR(hueDeg(labelColour(1)), 0.0, 1.0);  // the sequence starts at red
  for (int i = 1; i <= 20; ++i)
    for (int j = i + 1; j <= 20; ++j) {
      if (j <= 12) {
        const double gap = std::abs(hueDeg(labelColour(i)) - hueDeg(labelColour(j)));
        EXPECT_GE(std::min(gap, 360.0 - gap), 19.0) << "labels " << i << " and " << j;
      }
      // 85 among 1..12, 55 among 1..20 (the extractor's default max_planes).
      EXPECT_GT(cv::norm(labelColour(i) - labelColour(j)), j <= 12 ? 80.0 : 50.0) << "labels " << i << " and " << j;
    }
}

TEST(Overlay, DistinctColoursForLabelsOneToTwelve)
{
  // Twelve 8x8 blocks over one flat gray: their interiors must differ from each other and from the gray.
  const std::uint8_t g = 128;
  const cv::Mat gray(8, 8 * 12, CV_8UC1, cv::Scalar(g));
  cv::Mat labels(gray.size(), CV_16UC1);
  for (int k = 1; k <= 12; ++k)
    labels(cv::Rect(8 * (k - 1), 0, 8, 8)).setTo(k);
  const cv::Mat out = renderLabelOverlay(gray, labels);
  std::vector<cv::Vec3b> interior;
  for (int k = 1; k <= 12; ++k) {
    const cv::Vec3b c = out.at<cv::Vec3b>(4, 8 * (k - 1) + 4);
    EXPECT_GT(colourDistance(c, cv::Vec3b(g, g, g)), 40.0) << "label " << k << " barely tints the gray";
    interior.push_back(c);
  }
  for (int i = 0; i < 12; ++i)
    for (int j = i + 1; j < 12; ++j)
      EXPECT_GT(colourDistance(interior[i], interior[j]), 30.0) << "labels " << i + 1 << " and " << j + 1;
}

TEST(Overlay, BoundariesAreOnePixelDarkerOnTheLargerLabelSide)
{
  const std::uint8_t g = 200;
  const cv::Mat gray(20, 30, CV_8UC1, cv::Scalar(g));
  cv::Mat labels(gray.size(), CV_16UC1, cv::Scalar(0));
  labels(cv::Rect(5, 5, 10, 10)).setTo(2);   // columns 5..14
  labels(cv::Rect(15, 5, 10, 10)).setTo(4);  // columns 15..24, touching label 2
  const cv::Mat out = renderLabelOverlay(gray, labels);
  const auto brightness = [&](int u, int v) {
    const cv::Vec3b p = out.at<cv::Vec3b>(v, u);
    return p[0] + p[1] + p[2];
  };
  const cv::Vec3b interior2 = out.at<cv::Vec3b>(10, 9), interior4 = out.at<cv::Vec3b>(10, 20);
  const int b2 = brightness(9, 10), b4 = brightness(20, 10);

  // Label 2 against 0: its outer ring is the boundary, the next ring in is interior.
  for (const auto& [u, v] : {std::pair{5, 10}, {9, 5}, {9, 14}}) {
    EXPECT_LT(brightness(u, v), b2 - 60) << "(" << u << ", " << v << ") is not a dark boundary";
  }
  EXPECT_EQ(out.at<cv::Vec3b>(10, 6), interior2);
  EXPECT_EQ(out.at<cv::Vec3b>(6, 9), interior2);
  // The 0 side of the edge stays gray.
  EXPECT_EQ(out.at<cv::Vec3b>(10, 4), cv::Vec3b(g, g, g));
  EXPECT_EQ(out.at<cv::Vec3b>(4, 9), cv::Vec3b(g, g, g));
  // Between 2 and 4 the line is drawn once, on the side of 4: column 14 stays interior-2 (apart from its top/bottom).
  EXPECT_EQ(out.at<cv::Vec3b>(10, 14), interior2);
  EXPECT_LT(brightness(15, 10), b4 - 60);
  EXPECT_EQ(out.at<cv::Vec3b>(10, 16), interior4);
  // Right edge of label 4 against 0.
  EXPECT_LT(brightness(24, 10), b4 - 60);
  // A boundary keeps the label's hue: the darker shade is a uniform scaling of the colour, not black or gray.
  const cv::Scalar c4 = labelColour(4);
  const cv::Vec3b edge4 = out.at<cv::Vec3b>(10, 15);
  const double shade = edge4[2] / c4[2];  // label 4 is yellow: red is at full brightness
  EXPECT_GT(shade, 0.3);
  EXPECT_LT(shade, 0.8);
  for (int ch = 0; ch < 3; ++ch)
    EXPECT_NEAR(edge4[ch], shade * c4[ch], 1.5) << "channel " << ch;
  // A one-pixel label is all boundary and still coloured.
  cv::Mat dot(gray.size(), CV_16UC1, cv::Scalar(0));
  dot.at<std::uint16_t>(2, 2) = 9;
  EXPECT_NE(renderLabelOverlay(gray, dot).at<cv::Vec3b>(2, 2), cv::Vec3b(g, g, g));
}

TEST(Overlay, RegionOfInterestInputsWork)
{
  const cv::Mat big_gray = ramp({50, 40});
  cv::Mat big_labels(big_gray.size(), CV_16UC1, cv::Scalar(0));
  big_labels(cv::Rect(20, 10, 10, 10)).setTo(3);
  const cv::Rect roi(10, 5, 30, 25);
  const cv::Mat from_roi = renderLabelOverlay(big_gray(roi), big_labels(roi));
  const cv::Mat from_copy = renderLabelOverlay(big_gray(roi).clone(), big_labels(roi).clone());
  EXPECT_EQ(cv::norm(from_roi, from_copy, cv::NORM_INF), 0.0);
}

TEST(Overlay, BadInputRejected)
{
  const cv::Mat gray(10, 12, CV_8UC1, cv::Scalar(50));
  const cv::Mat labels(10, 12, CV_16UC1, cv::Scalar(1));
  expectInputError([&] { renderLabelOverlay(cv::Mat(), labels); }, "gray image is empty");
  expectInputError([&] { renderLabelOverlay(gray, cv::Mat()); }, "label map is empty");
  expectInputError([&] { renderLabelOverlay(cv::Mat(10, 12, CV_8UC3), labels); }, "CV_8UC3");
  expectInputError([&] { renderLabelOverlay(cv::Mat(10, 12, CV_16UC1), labels); }, "CV_16UC1");
  expectInputError([&] { renderLabelOverlay(gray, cv::Mat(10, 12, CV_8UC1, cv::Scalar(1))); }, "CV_8UC1");
  expectInputError([&] { renderLabelOverlay(gray, cv::Mat(10, 12, CV_32SC1, cv::Scalar(1))); }, "CV_32SC1");
  expectInputError([&] { renderLabelOverlay(gray, labels.rowRange(0, 9)); }, "12x9");
  expectInputError([&] { renderLabelOverlay(gray, labels, -0.1); }, "alpha");
  expectInputError([&] { renderLabelOverlay(gray, labels, 1.5); }, "alpha");
  expectInputError([&] { renderLabelOverlay(gray, labels, std::nan("")); }, "alpha");
  expectInputError([] { labelColour(0); }, "label 0");
  expectInputError([] { labelColour(-3); }, "label -3");
}

}  // namespace
}  // namespace facade
