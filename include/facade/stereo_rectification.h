#pragma once
/// \file stereo_rectification.h
/// \brief Rectification of an unrectified stereo pair (undistortion + rotation into a common image plane) with the
/// maps of a StereoRig, computed once and reused for every frame.

#include <string>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"

namespace facade {

/// \brief A left / right image pair.
struct StereoPair
{
  cv::Mat left;
  cv::Mat right;
};

/// \brief Undistorts and rectifies the images of an unrectified stereo rig (cv::initUndistortRectifyMap +
/// cv::remap, bilinear, black outside the source image), so that a scene point lies on the same row of both outputs
/// at a disparity `D = f·B / Z` of the rig's rectified calibration.
///
/// \code
/// const facade::StereoRig rig = facade::readCalibrationFile("stereo.yml");
/// const facade::StereoRectifier rectifier(rig);              // maps computed here, once
/// for (const auto& [left, right] : frames) {
///   const facade::StereoPair rectified = rectifier.rectify(left, right);
///   cv::Mat disparity_px = facade::StereoMatcher().compute(rectified.left, rectified.right);
/// }
/// \endcode
class StereoRectifier
{
public:
  /// \brief Computes both maps; throws facade::InputError naming rig.source when the rig does not describe the
  /// unrectified cameras (rig.unrectified empty).
  explicit StereoRectifier(const StereoRig& rig);

  /// \brief Size the inputs must have (the cameras' image size).
  const cv::Size& inputSize() const { return input_size_; }
  /// \brief Size of the rectified images.
  const cv::Size& rectifiedSize() const { return rectified_size_; }
  /// \brief The rectified calibration that holds for the outputs.
  const StereoCalibration& calibration() const { return calibration_; }

  /// \brief Rectifies a pair; both 8- or 16-bit, 1, 3 or 4 channels, of inputSize() and of one type. Throws
  /// facade::InputError otherwise.
  StereoPair rectify(const cv::Mat& left, const cv::Mat& right) const;

  /// \brief Rectifies the left image alone (e.g. the colour image whose gray version was matched).
  cv::Mat rectifyLeft(const cv::Mat& image) const;
  /// \brief Rectifies the right image alone.
  cv::Mat rectifyRight(const cv::Mat& image) const;

private:
  cv::Mat remap(const cv::Mat& image, const cv::Mat& map_xy, const cv::Mat& map_fraction, const char* which) const;

  cv::Size input_size_;
  cv::Size rectified_size_;
  StereoCalibration calibration_;
  std::string source_;
  cv::Mat left_map_xy_, left_map_fraction_;  // fixed-point maps (CV_16SC2 + CV_16UC1): remap's fast path
  cv::Mat right_map_xy_, right_map_fraction_;
};

}  // namespace facade
