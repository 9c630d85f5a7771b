#pragma once
/// \file calibration.h
/// \brief Rectified stereo calibration: focal length, baseline and principal point.

#include <string>

namespace facade {

/// \brief Intrinsics of the rectified left camera and the stereo baseline.
///
/// Disparity and depth relate by `D = focal_px * baseline_m / Z`; a pixel (u, v) with depth Z back-projects to
/// `X = (u - cx_px) Z / focal_px`, `Y = (v - cy_px) Z / focal_px`.
struct StereoCalibration
{
  double focal_px = 0.0;    ///< f, in pixels (fx = fy after rectification)
  double baseline_m = 0.0;  ///< B, in metres
  double cx_px = 0.0;       ///< principal point column
  double cy_px = 0.0;       ///< principal point row

  /// \brief f·B in pixel·metres: the disparity of a point at 1 m.
  double focalBaseline() const { return focal_px * baseline_m; }

  /// \brief Throws facade::InputError naming \p what unless f > 0, B > 0 and all four values are finite.
  void validate(const std::string& what = "calibration") const;

  /// \brief Parses "f,B,cx,cy" (the `--calib` flag); throws facade::InputError on anything else.
  static StereoCalibration parse(const std::string& text);

  /// \brief The same calibration for a frame scaled by \p factor in both axes (f, cx, cy scale; B does not).
  StereoCalibration scaled(double factor) const;
};

}  // namespace facade
