#pragma once
/// \file pcl_baselines.h
/// \brief PCL's own plane segmentations of a frame, the baselines the evaluation reports beside FacadeSegmenter:
/// IntegralImageNormalEstimation + OrganizedMultiPlaneSegmentation, and iterated SACSegmentationFromNormals
/// (SACMODEL_NORMAL_PLANE), both on the metric back-projected cloud, each pixel labelled by the plane whose inliers
/// hold it. The parameters and why they were chosen: docs/benchmarks.md, "PCL baselines".

#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/plane.h"

namespace facade {

/// \brief The planes a baseline found and the pixels each one holds.
struct BaselineSegmentation
{
  cv::Mat labels;                   ///< CV_16UC1, 0 = no plane, k = planes[k - 1]
  std::vector<Plane> planes;        ///< disparity form, for evaluateFacades
  std::vector<MetricPlane> metric;  ///< the same planes as PCL found them, n·X = d
  std::vector<long long> pixels;    ///< labelled pixels per plane
  double normals_ms = 0.0;          ///< IntegralImageNormalEstimation
  double segmentation_ms = 0.0;     ///< the plane search itself
};

/// \brief One of PCL's plane pipelines with stated parameters.
///
/// \code
/// facade::PclPlaneBaseline baseline(facade::PclPlaneBaseline::Options::organized());
/// facade::BaselineSegmentation result = baseline.segment(disparity_px, calibration);
/// \endcode
class PclPlaneBaseline
{
public:
  enum class Method
  {
    OrganizedMultiPlane,  ///< OrganizedMultiPlaneSegmentation::segment() then refine()
    SacNormalPlane        ///< SACSegmentationFromNormals, best plane, remove its inliers, repeat
  };

  struct Options
  {
    Method method = Method::OrganizedMultiPlane;
    // IntegralImageNormalEstimation, COVARIANCE_MATRIX (both methods).
    double max_depth_change_factor = 0.2;  ///< PCL's default 0.02 marks most of a stereo facade as depth edge
    double normal_smoothing_px = 20.0;     ///< window side (PCL's default: 10)
    // OrganizedMultiPlaneSegmentation.
    double organized_min_inliers_fraction = 0.005;  ///< of the frame's pixels (780 at 500×312)
    double organized_angular_threshold_deg = 5.0;
    double organized_distance_threshold_m = 0.02;  ///< PCL's default; PCL scales it by z²
    double organized_max_curvature = 0.2;
    // Iterated SACSegmentationFromNormals, SAC_RANSAC, optimised coefficients.
    double sac_distance_threshold_m = 0.4;
    double sac_normal_distance_weight = 0.1;
    int sac_max_iterations = 1000;
    double sac_min_inliers_fraction = 0.01;  ///< stop when the best plane holds fewer of the frame's pixels
    int sac_max_planes = 12;

    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
    /// \brief The OrganizedMultiPlaneSegmentation pipeline with the values above.
    static Options organized();
    /// \brief The iterated SACSegmentationFromNormals pipeline with the values above.
    static Options sacNormals();
  };

  PclPlaneBaseline() = default;
  explicit PclPlaneBaseline(const Options& options);
  const Options& options() const { return options_; }

  /// \brief Segments the metric cloud of \p disparity_px (CV_32FC1, NaN or <= 0 invalid) under \p calibration.
  /// Throws facade::InputError for a wrong type or an invalid calibration; an all-invalid disparity gives a valid
  /// result without planes. A plane through the camera centre (no disparity form) is dropped with its pixels.
  BaselineSegmentation segment(const cv::Mat& disparity_px, const StereoCalibration& calibration) const;

private:
  Options options_;
};

/// \brief "pcl-omps" or "pcl-sac" (the names of the evaluation's reports).
std::string toString(PclPlaneBaseline::Method method);

}  // namespace facade
