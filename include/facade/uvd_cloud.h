#pragma once
/// \file uvd_cloud.h
/// \brief Disparity maps ⇄ organised (u, v, -depth_scale·D) clouds, and metric back-projection.

#include <cmath>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"

namespace facade {

/// \brief Whether a disparity in pixels is valid: finite and > 0 (docs/frames.md; in memory invalid pixels are NaN).
inline bool isValidDisparity(float disparity_px)
{
  return std::isfinite(disparity_px) && disparity_px > 0.0f;
}

/// \brief Lifts CV_32F disparity (pixels, NaN or <= 0 invalid) to an organised cloud, width = W, height = H,
/// point (u, v) = (u, v, -depth_scale·D), NaN where invalid, is_dense = false.
/// Throws facade::InputError for an empty or non-CV_32FC1 map, a map of one row (PCL calls a cloud of height 1
/// unorganised) or depth_scale <= 0.
pcl::PointCloud<pcl::PointXYZ> uvdCloudFromDisparity(const cv::Mat& disparity_px, double depth_scale = 1.0);
/// \brief The same into \p cloud, which keeps its memory when it already holds W·H points (a frame loop's).
void uvdCloudFromDisparity(const cv::Mat& disparity_px, double depth_scale, pcl::PointCloud<pcl::PointXYZ>& cloud);

/// \brief Inverse of uvdCloudFromDisparity: D = -z / depth_scale at (u, v); NaN where the point is not finite.
/// Throws facade::InputError for an unorganised cloud.
cv::Mat disparityFromUvdCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale = 1.0);
/// \brief The same into \p disparity_px (cv::Mat::create: its memory stays when it is already H×W CV_32FC1).
void disparityFromUvdCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale, cv::Mat& disparity_px);

/// \brief Back-projects disparity to an organised metric cloud in the left camera frame (x right, y down,
/// z forward, metres): Z = fB/D, X = (u - cx) Z / f, Y = (v - cy) Z / f; NaN where invalid. A one-row map is
/// facade::InputError, as for uvdCloudFromDisparity.
pcl::PointCloud<pcl::PointXYZ> metricCloudFromDisparity(const cv::Mat& disparity_px,
                                                        const StereoCalibration& calibration);

/// \brief Disparity of an organised metric cloud (e.g. a depth camera's): D = fB / Z; NaN where Z is not finite
/// or Z <= 0. Throws facade::InputError for an unorganised cloud.
cv::Mat disparityFromMetricCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const StereoCalibration& calibration);

/// \brief The organised \p cloud with a label per point from the CV_16UC1 map \p labels (same W×H): the form of
/// cloud.pcd and cloud_metric.pcd. Throws facade::InputError on a size or type mismatch.
pcl::PointCloud<pcl::PointXYZL> labelledCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const cv::Mat& labels);

/// \brief Number of finite, positive disparities in \p disparity_px.
int countValidDisparities(const cv::Mat& disparity_px);

}  // namespace facade
