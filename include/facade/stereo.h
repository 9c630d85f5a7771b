#pragma once
/// \file stereo.h
/// \brief Dense disparity from a rectified stereo pair with OpenCV's StereoSGBM.

#include <opencv2/core/mat.hpp>

namespace facade {

/// \brief Rectified left/right pair → CV_32F disparity in pixels, NaN where StereoSGBM found no match.
///
/// \code
/// facade::StereoMatcher matcher;                       // defaults suit 500-1300 px wide frames
/// cv::Mat disparity_px = matcher.compute(left, right);  // CV_32F, NaN invalid
/// \endcode
class StereoMatcher
{
public:
  struct Options
  {
    int min_disparity = 0;
    int num_disparities = 0;  ///< multiple of 16; 0 = from the width (width / 8, rounded up to 16, at least 64)
    int block_size = 5;       ///< odd, 1..11
    int p1 = 0;               ///< 0 = 8·block_size²
    int p2 = 0;               ///< 0 = 32·block_size²
    int disp12_max_diff = 1;  ///< left-right consistency, pixels (< 0 disables)
    int pre_filter_cap = 63;
    int uniqueness_ratio = 10;  ///< percent
    int speckle_window_size = 100;
    int speckle_range = 2;  ///< in pixels of disparity
    bool full_dp = false;   ///< StereoSGBM::MODE_HH (8 paths) instead of MODE_SGBM_3WAY
  };

  StereoMatcher() = default;
  explicit StereoMatcher(const Options& options) : options_(options) {}

  const Options& options() const { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// \brief The disparity of \p left against \p right (both CV_8UC1, same size); throws facade::InputError on
  /// empty, multi-channel, non-8-bit or mismatched images and on invalid options. Negative or invalid SGBM output
  /// becomes NaN; the left columns with no possible match (u < min_disparity + num_disparities) are NaN too.
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right) const;

private:
  Options options_;
};

}  // namespace facade
