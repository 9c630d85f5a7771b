#pragma once
/// \file calibration.h
/// \brief Rectified stereo calibration (focal length, baseline, principal point) and the calibration files it is read
/// from: KITTI's `calib_cam_to_cam.txt` and OpenCV FileStorage YAML / XML / JSON (docs/calibration.md).

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/types.hpp>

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

  /// \brief Throws facade::InputError naming \p what unless all four values are finite, 0 < f <= 1e6 px,
  /// 0 < B <= 1000 m and |cx|, |cy| <= 1e6 px (bounds far beyond any camera: a typo is named here).
  void validate(const std::string& what = "calibration") const;

  /// \brief Parses "f,B,cx,cy" (the `--calib` flag); throws facade::InputError on anything else.
  static StereoCalibration parse(const std::string& text);

  /// \brief The same calibration for a frame scaled by \p factor in both axes (f, cx, cy scale; B does not).
  StereoCalibration scaled(double factor) const;
};

/// \brief Whether the pair that goes with a calibration file is rectified already (see StereoRig::needsRectification).
enum class PairInput
{
  kAuto,        ///< decide from the file's content and the image size
  kRectified,   ///< the images are rectified: use the file's rectified projections only
  kUnrectified  ///< the images come straight from the cameras: rectify them
};

/// \brief One camera of a stereo rig before rectification, and the rotation that rectifies it.
struct UnrectifiedCamera
{
  cv::Matx33d camera_matrix = cv::Matx33d::eye();        ///< K, pixels
  std::vector<double> distortion;                        ///< OpenCV order k1 k2 p1 p2 [k3 [k4 k5 k6 ...]]; may be empty
  cv::Matx33d rectifying_rotation = cv::Matx33d::eye();  ///< camera frame → rectified frame (R1 / R2, KITTI R_rect_xx)
};

/// \brief The two cameras before rectification: what cv::initUndistortRectifyMap needs for each.
struct UnrectifiedRig
{
  cv::Size image_size;                                       ///< of the images as the cameras deliver them
  UnrectifiedCamera left;                                    ///< OpenCV's camera 1, KITTI's camera 2 (or 0)
  UnrectifiedCamera right;                                   ///< OpenCV's camera 2, KITTI's camera 3 (or 1)
  cv::Matx33d rectified_camera_matrix = cv::Matx33d::eye();  ///< [f 0 cx; 0 f cy; 0 0 1] of both rectified images
  cv::Size rectified_size;                                   ///< size of the rectified images
};

/// \brief Everything a calibration file says about a stereo rig: the rectified calibration, the image size it is
/// valid for and, when the file describes the cameras before rectification, how to rectify their images.
///
/// \code
/// const facade::StereoRig rig = facade::readCalibrationFile("calib_cam_to_cam.txt");
/// facade::StereoPair pair{left, right};
/// if (rig.needsRectification(left.size(), "the image left.png"))
///   pair = facade::StereoRectifier(rig).rectify(left, right);  // facade/stereo_rectification.h
/// cv::Mat disparity_px = facade::StereoMatcher().compute(pair.left, pair.right);
/// // D = f·B / Z with f, B = rig.calibration.focal_px, rig.calibration.baseline_m
/// \endcode
struct StereoRig
{
  StereoCalibration calibration;  ///< the rectified left camera and the baseline
  /// Size of the rectified images (and of their disparity maps); 0x0 when the file does not give it.
  cv::Size rectified_size;
  /// The file gives the rectified projections (P1/P2, Q, P_rect_xx) that a pair rectified elsewhere was made with;
  /// false when the rectification is computed here (intrinsics + R, T only).
  bool rectified_projections = true;
  std::optional<UnrectifiedRig> unrectified;  ///< the cameras before rectification, when the file describes them
  std::string source;                         ///< the file it came from, for messages

  /// \brief Whether a pair of \p image_size must be rectified with this rig before matching, after checking that the
  /// size is one the file is valid for.
  ///
  /// kAuto: rectify when the file describes the unrectified cameras and \p image_size is their image size; else
  /// take the pair as rectified. Throws facade::InputError naming source, the expected size(s) and \p image_what
  /// (e.g. "the image left.png") on a size mismatch, or when \p input asks for what the file cannot give.
  bool needsRectification(const cv::Size& image_size, const std::string& image_what,
                          PairInput input = PairInput::kAuto) const;

  /// \brief Throws facade::InputError unless an image or disparity map of \p size, in the rectified frame, fits
  /// rectified_size (when known). \p what names it ("the disparity map D.png").
  void requireRectifiedSize(const cv::Size& size, const std::string& what) const;
};

/// \brief Options of the calibration file readers.
struct CalibrationFileOptions
{
  /// KITTI: the left camera of the pair, 2 (colour cameras 2 and 3, KITTI's stereo benchmarks) or 0 (gray 0 and 1).
  int kitti_left_camera = 2;
  /// OpenCV file with intrinsics and R, T only: cv::stereoRectify's free scaling. 0 keeps only valid pixels (no black
  /// border for the matcher and the classifier to stumble on); 1 keeps every source pixel; -1 is OpenCV's default.
  double rectify_alpha = 0.0;
};

/// \brief Reads KITTI's `calib_cam_to_cam.txt`: the rectified calibration from P_rect_L and P_rect_R (L = 2 or 0,
/// R = L + 1): f = P_rect_L[0], cx = P_rect_L[2], cy = P_rect_L[6], B = (P_rect_L[3] - P_rect_R[3]) / f; the rectified
/// size from S_rect_L; the unrectified cameras from S_x, K_x, D_x, R_rect_x when all are there.
/// Throws facade::IoError (unreadable) or facade::InputError (missing key, bad numbers) naming \p path.
StereoRig readKittiCalibration(const std::string& path, int left_camera = 2);

/// \brief Reads an OpenCV FileStorage file (YAML, XML or JSON) written after cv::stereoCalibrate / cv::stereoRectify.
///
/// Keys: K1 | M1 | cameraMatrix1, D1 | distCoeffs1 (same for 2), R, T, R1, R2, P1, P2, Q, and image_size | imageSize
/// | image_width + image_height. With P1, P2: f = P1(0,0), cx = P1(0,2), cy = P1(1,2), B = -P2(0,3) / P2(0,0); with
/// only Q: f = Q(2,3), cx = -Q(0,3), cy = -Q(1,3), B = 1 / Q(3,2); with only K1, D1, K2, D2, R, T and the image size:
/// rectified here by cv::stereoRectify (CALIB_ZERO_DISPARITY, alpha = \p rectify_alpha). T, and P2's fourth column,
/// are in metres. Throws facade::IoError / facade::InputError naming \p path.
StereoRig readOpenCvCalibration(const std::string& path, double rectify_alpha = 0.0);

/// \brief Reads either format, told apart by content: a file whose lines are `KEY: numbers` with a P_rect_ key is
/// KITTI's, anything else is handed to cv::FileStorage. Throws naming \p path when it is neither.
StereoRig readCalibrationFile(const std::string& path, const CalibrationFileOptions& options = {});

}  // namespace facade
