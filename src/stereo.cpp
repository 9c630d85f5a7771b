#include "facade/stereo.h"

#include <algorithm>
#include <limits>
#include <string>

#include <opencv2/calib3d.hpp>

#include "facade/errors.h"

namespace facade {
namespace {

void require(bool condition, const std::string& problem)
{
  if (!condition)
    throw InputError("StereoMatcher: " + problem);
}

void requireGray8(const cv::Mat& image, const char* which)
{
  require(!image.empty(), std::string(which) + " image is empty");
  require(image.type() == CV_8UC1,
          std::string(which) + " image is " + cv::typeToString(image.type()) + "; expected 8-bit gray (CV_8UC1)");
}

// Enough range for a facade a few metres away in a 500-1300 px wide frame, in StereoSGBM's steps of 16.
int defaultNumDisparities(int width)
{
  return std::max(64, 16 * ((width + 127) / 128));
}

}  // namespace

cv::Mat StereoMatcher::compute(const cv::Mat& left, const cv::Mat& right) const
{
  requireGray8(left, "left");
  requireGray8(right, "right");
  require(left.size() == right.size(), "left image is " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                                           " but right image is " + std::to_string(right.cols) + "x" +
                                           std::to_string(right.rows) + "; expected a rectified pair of one size");

  const Options& o = options_;
  const int num_disparities = o.num_disparities == 0 ? defaultNumDisparities(left.cols) : o.num_disparities;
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
  const int unmatched_columns = std::max(0, o.min_disparity + num_disparities);
  require(unmatched_columns < left.cols, "min_disparity + num_disparities = " + std::to_string(unmatched_columns) +
                                             " leaves no matchable column in a " + std::to_string(left.cols) +
                                             " px wide image; lower num_disparities");

  const cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      o.min_disparity, num_disparities, o.block_size, p1, p2, o.disp12_max_diff, o.pre_filter_cap, o.uniqueness_ratio,
      o.speckle_window_size, o.speckle_range, o.full_dp ? cv::StereoSGBM::MODE_HH : cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat fixed_point;
  sgbm->compute(left, right, fixed_point);

  const float scale = 1.0f / cv::StereoMatcher::DISP_SCALE;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat disparity_px(left.size(), CV_32FC1);
  for (int v = 0; v < left.rows; ++v) {
    const int16_t* in = fixed_point.ptr<int16_t>(v);
    float* out = disparity_px.ptr<float>(v);
    for (int u = 0; u < left.cols; ++u) {
      // SGBM marks "no match" as (min_disparity - 1)·16, which is a positive value once min_disparity > 1.
      const bool invalid =
          u < unmatched_columns || in[u] == (o.min_disparity - 1) * cv::StereoMatcher::DISP_SCALE || in[u] <= 0;
      out[u] = invalid ? nan : in[u] * scale;
    }
  }
  return disparity_px;
}

}  // namespace facade
