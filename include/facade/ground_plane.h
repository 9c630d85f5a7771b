#pragma once
/// \file ground_plane.h
/// \brief The ground under the camera and the world's up direction in the camera frame: fitted to the disparity of
/// the lower image, or given (an IMU's gravity). Height above the ground and the tilt of a plane from vertical
/// follow from it: the classifier's height and verticality features and the labeling's verticality prior use them.

#include <cstddef>
#include <optional>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"

namespace facade {

/// \brief Up and the camera's height above the ground, in the left camera frame (x right, y down, z forward, metres).
struct GroundPlane
{
  Eigen::Vector3d up{0.0, -1.0, 0.0};  ///< unit, pointing up
  double camera_height_m = 0.0;        ///< the camera's height above the ground, along up
  bool fitted = false;                 ///< camera_height_m (and up, unless given) come from a plane fitted here
  std::size_t inliers = 0;             ///< sampled pixels of the lower image within inlier_px of the fitted plane

  /// \brief Height above the ground of a point X of the camera frame: camera_height_m + up·X.
  double heightOf(const Eigen::Vector3d& point_m) const { return camera_height_m + up.dot(point_m); }
  /// \brief The angle between a plane of normal \p normal and the vertical, in degrees: 0 for a wall, 90 for the
  /// ground (asin |n̂·up|).
  double tiltFromVerticalDeg(const Eigen::Vector3d& normal) const;
};

/// \brief The camera and the ground of a frame: what the classifier's geometric features (height above the ground,
/// tilt from vertical) and the labeling's verticality prior need. The calibration is that of the frame's pixels.
struct SceneGeometry
{
  StereoCalibration calibration;
  GroundPlane ground;
};

/// \brief Fits the ground by RANSAC on the valid disparities of the lower image, among the planes that could be a
/// ground: normal within max_tilt_deg of the prior up (the given one, else the camera's -y: a roughly level camera),
/// the camera between min_camera_height_m and max_camera_height_m above it. The plane with most pixels within
/// inlier_px wins and is refitted to them by least squares in disparity space (where the noise is).
///
/// \code
/// const facade::GroundPlane ground = facade::GroundPlaneEstimator().estimate(disparity_px, calibration);
/// const double h = ground.heightOf(point_m);  // metres above the road
/// \endcode
class GroundPlaneEstimator
{
public:
  struct Options
  {
    double max_tilt_deg = 20.0;  ///< the ground's normal from the prior up; 8° with a given up (an IMU)
    double max_tilt_given_up_deg = 8.0;
    double min_camera_height_m = 0.3;
    double max_camera_height_m = 4.0;
    double inlier_px = 0.5;      ///< |plane(u, v) - D|
    double max_depth_m = 40.0;   ///< pixels farther away are not used (their disparity says little)
    int iterations = 300;
    int stride_px = 2;           ///< every stride-th row and column of the lower image
    /// A plane is the ground only when this share of the lower image's pixels are its inliers.
    double min_inlier_share = 0.05;
    /// camera_height_m when no plane qualifies (then fitted = false): a car's or a robot's camera.
    double fallback_camera_height_m = 1.5;
    unsigned seed = 1;

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
  };

  GroundPlaneEstimator() = default;
  explicit GroundPlaneEstimator(const Options& options) : options_(options) {}
  const Options& options() const { return options_; }

  /// \brief The ground of one frame (CV_32F disparity in pixels, NaN invalid). With \p up given (unit length after
  /// normalisation; facade::InputError when it is zero or not finite), it is the result's up and the ground's prior;
  /// without, the fitted ground's normal is. No qualifying plane: fitted = false, up = the prior, the fallback height.
  GroundPlane estimate(const cv::Mat& disparity_px, const StereoCalibration& calibration,
                       const std::optional<Eigen::Vector3d>& up = std::nullopt) const;

private:
  Options options_;
};

/// \brief A frame's SceneGeometry: its calibration and GroundPlaneEstimator(options).estimate() of its disparity.
SceneGeometry estimateSceneGeometry(const cv::Mat& disparity_px, const StereoCalibration& calibration,
                                    const std::optional<Eigen::Vector3d>& up = std::nullopt,
                                    const GroundPlaneEstimator::Options& options = {});

}  // namespace facade
