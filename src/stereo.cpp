#include "facade/stereo.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/errors.h"

namespace facade {
namespace {

void require(bool condition, const std::string& problem)
{
  if (!condition)
    throw InputError("StereoMatcher: " + problem);
}

void requireEightBit(const cv::Mat& image, const char* which)
{
  require(!image.empty(), std::string(which) + " image is empty");
  require(image.type() == CV_8UC1 || image.type() == CV_8UC3,
          std::string(which) + " image is " + cv::typeToString(image.type()) +
              "; expected 8-bit gray (CV_8UC1) or colour (CV_8UC3)");
}

cv::Mat gray(const cv::Mat& image)
{
  if (image.channels() == 1)
    return image;
  cv::Mat out;
  cv::cvtColor(image, out, cv::COLOR_BGR2GRAY);
  return out;
}

/// CV_8UC1, 255 where the mean |∂I/∂u| (Sobel, in grey levels per pixel) over a window_px square reaches min_texture.
cv::Mat textured(const cv::Mat& gray_image, double min_texture, int window_px)
{
  cv::Mat gradient;
  cv::Sobel(gray_image, gradient, CV_32F, 1, 0, 3, 1.0 / 8.0);  // the 3x3 Sobel sums 8 differences of one pixel
  gradient = cv::abs(gradient);
  cv::blur(gradient, gradient, cv::Size(window_px, window_px), cv::Point(-1, -1), cv::BORDER_REFLECT);
  return gradient >= min_texture;
}

}  // namespace

int StereoMatcher::Options::searchedDisparities(int width_px) const
{
  // The default: enough range for a facade a few metres away in a 500-1300 px wide frame, in StereoSGBM's steps
  // of 16.
  return num_disparities != 0 ? num_disparities : std::max(64, 16 * ((width_px + 127) / 128));
}

StereoMatcher::Options StereoMatcher::Options::forCalibration(const StereoCalibration& calibration,
                                                              double nearest_depth_m)
{
  calibration.validate("StereoMatcher::Options::forCalibration");
  if (!(nearest_depth_m > 0.0) || !std::isfinite(nearest_depth_m))
    throw InputError("StereoMatcher::Options::forCalibration: nearest_depth_m must be positive and finite");
  constexpr int kMinNumDisparities = 32;
  constexpr int kMaxNumDisparities = 1024;
  const double widest_px = calibration.focalBaseline() / nearest_depth_m;
  Options options;
  options.num_disparities =
      std::clamp(16 * static_cast<int>(std::ceil(widest_px / 16.0)), kMinNumDisparities, kMaxNumDisparities);
  return options;
}

StereoMatcher::Options StereoMatcher::Options::plainSgbm()
{
  Options options;
  options.match_left_band = false;
  options.min_texture = 0.0;
  return options;
}

cv::Mat StereoMatcher::compute(const cv::Mat& left_image, const cv::Mat& right_image) const
{
  requireEightBit(left_image, "left");
  requireEightBit(right_image, "right");
  require(left_image.type() == right_image.type(), "left image is " + cv::typeToString(left_image.type()) +
                                                       " but right image is " + cv::typeToString(right_image.type()) +
                                                       "; expected both gray or both colour");
  require(left_image.size() == right_image.size(),
          "left image is " + std::to_string(left_image.cols) + "x" + std::to_string(left_image.rows) +
              " but right image is " + std::to_string(right_image.cols) + "x" + std::to_string(right_image.rows) +
              "; expected a rectified pair of one size");
  const cv::Mat left = gray(left_image);
  const cv::Mat right = gray(right_image);

  const Options& o = options_;
  const int num_disparities = o.searchedDisparities(left.cols);
  require(num_disparities > 0 && num_disparities % 16 == 0,
          "num_disparities " + std::to_string(o.num_disparities) + " must be a positive multiple of 16 (0 = auto)");
  require(o.block_size >= 1 && o.block_size <= 11 && o.block_size % 2 == 1,
          "block_size " + std::to_string(o.block_size) + " must be odd and in 1..11");
  const int p1 = o.p1 == 0 ? 8 * o.block_size * o.block_size : o.p1;
  const int p2 = o.p2 == 0 ? 32 * o.block_size * o.block_size : o.p2;
  require(p1 > 0 && p2 > p1,
          "p1 " + std::to_string(p1) + " and p2 " + std::to_string(p2) + " must satisfy 0 < p1 < p2 (0 = default)");
  require(o.pre_filter_cap > 0, "pre_filter_cap must be > 0");
  require(o.uniqueness_ratio >= 0 && o.speckle_window_size >= 0 && o.speckle_range >= 0,
          "uniqueness_ratio, speckle_window_size and speckle_range must be >= 0");
  require(o.min_texture >= 0.0 && std::isfinite(o.min_texture), "min_texture must be >= 0 and finite");
  require(o.texture_window_px >= 1 && o.texture_window_px % 2 == 1 && o.texture_window_px <= 31,
          "texture_window_px " + std::to_string(o.texture_window_px) + " must be odd and in 1..31");
  // SGBM searches no match for the first min_disparity + num_disparities columns: pad them on, or leave them NaN.
  const int band = std::max(0, o.min_disparity + num_disparities);
  require(o.match_left_band || band < left.cols, "min_disparity + num_disparities = " + std::to_string(band) +
                                                     " leaves no matchable column in a " + std::to_string(left.cols) +
                                                     " px wide image; lower num_disparities");
  const int pad = o.match_left_band ? band : 0;
  const int unmatched_columns = o.match_left_band ? 0 : band;

  const cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      o.min_disparity, num_disparities, o.block_size, p1, p2, o.disp12_max_diff, o.pre_filter_cap, o.uniqueness_ratio,
      o.speckle_window_size, o.speckle_range, o.full_dp ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat fixed_point;
  if (pad > 0) {
    cv::Mat padded_left, padded_right;
    cv::copyMakeBorder(left, padded_left, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(right, padded_right, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    sgbm->compute(padded_left, padded_right, fixed_point);
    fixed_point = fixed_point.colRange(pad, fixed_point.cols);
  } else {
    sgbm->compute(left, right, fixed_point);
  }
  const cv::Mat texture = o.min_texture > 0.0 ? textured(left, o.min_texture, o.texture_window_px) : cv::Mat();

  const float scale = 1.0f / cv::StereoMatcher::DISP_SCALE;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat disparity_px(left.size(), CV_32FC1);
  for (int v = 0; v < left.rows; ++v) {
    const int16_t* in = fixed_point.ptr<int16_t>(v);
    const std::uint8_t* has_texture = texture.empty() ? nullptr : texture.ptr<std::uint8_t>(v);
    float* out = disparity_px.ptr<float>(v);
    for (int u = 0; u < left.cols; ++u) {
      // SGBM marks "no match" as (min_disparity - 1)·16, which is a positive value once min_disparity > 1.
      const bool invalid = u < unmatched_columns || in[u] == (o.min_disparity - 1) * cv::StereoMatcher::DISP_SCALE ||
                           in[u] <= 0 || (has_texture && !has_texture[u]);
      out[u] = invalid ? nan : in[u] * scale;
    }
  }
  return disparity_px;
}

}  // namespace facade
