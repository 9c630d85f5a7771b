#pragma once
/// \file stereo.h
/// \brief Dense disparity from a rectified stereo pair with OpenCV's StereoSGBM.

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"

namespace facade {

/// \brief Rectified left/right pair → CV_32F disparity in pixels, NaN where StereoSGBM found no match or the left
/// image has no texture to match.
///
/// Beyond StereoSGBM itself (docs/stereo.md has the measurements on KITTI's LiDAR ground truth):
/// - the left band of num_disparities columns, where SGBM does not search, is matched too: both images are padded
///   on the left first, so a pixel at column u gets a disparity whenever its match lies inside the right image
///   (D <= u);
/// - pixels whose window has no horizontal texture (saturated or flat sky, glare) are invalid: SGBM fills them from
///   their surroundings with values no match supports;
/// - with a calibration, the search range follows the nearest depth of interest (forCalibration()).
///
/// \code
/// facade::StereoMatcher matcher(facade::StereoMatcher::Options::forCalibration(calibration));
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
    /// Match the band u < min_disparity + num_disparities too (both images padded on the left); false leaves it NaN,
    /// as StereoSGBM alone does.
    bool match_left_band = true;
    /// A pixel whose mean |∂I/∂u| over a texture_window_px square is below this (grey levels per pixel) is invalid;
    /// 0 disables the gate. 0.1 removes saturated sky and glare and keeps real surfaces (docs/stereo.md).
    double min_texture = 0.1;
    int texture_window_px = 5;

    /// \brief The settings this project measured (the defaults above) with the search range from the camera:
    /// num_disparities = f·B / nearest_depth_m rounded up to 16 (at least 32), so that nothing nearer than
    /// \p nearest_depth_m is wanted and nothing farther is missed.
    static Options forCalibration(const StereoCalibration& calibration, double nearest_depth_m = 3.0);
    /// \brief StereoSGBM as this class ran it before the band, texture and range changes: the left band NaN, no
    /// texture gate. facade_synth's `sgbm` mode keeps it so that its scenes stay a fixed reference.
    static Options plainSgbm();
    /// \brief The disparities compute() searches for an image \p width_px wide: num_disparities, or when it is 0
    /// the default for the width (width / 8 rounded up to 16, at least 64).
    int searchedDisparities(int width_px) const;
  };

  StereoMatcher() = default;
  explicit StereoMatcher(const Options& options) : options_(options) {}

  const Options& options() const { return options_; }
  void setOptions(const Options& options) { options_ = options; }

  /// \brief The disparity of \p left against \p right: both 8-bit, both gray (CV_8UC1) or both BGR (CV_8UC3, matched
  /// on their gray conversion), of one size; throws facade::InputError on empty, mismatched or other images and on
  /// invalid options. Negative or invalid SGBM output and untextured pixels become NaN; without match_left_band the
  /// left columns u < min_disparity + num_disparities are NaN too.
  cv::Mat compute(const cv::Mat& left, const cv::Mat& right) const;

private:
  Options options_;
};

}  // namespace facade
