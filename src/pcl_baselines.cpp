#include "facade/pcl_baselines.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <memory>

#include <pcl/common/angles.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>

#include "facade/errors.h"
#include "facade/uvd_cloud.h"
#include "stopwatch.h"

namespace facade {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using detail::Clock;
using detail::msSince;

constexpr int kPclSerial = -1;  // PCL's "no OpenMP" thread count for sample consensus

void requirePositive(double value, const char* field)
{
  if (!(value > 0.0) || !std::isfinite(value))
    throw InputError(std::string("PclPlaneBaseline::Options: ") + field + " must be positive and finite");
}

void requireFraction(double value, const char* field)
{
  if (!(value >= 0.0 && value <= 1.0))
    throw InputError(std::string("PclPlaneBaseline::Options: ") + field + " must be in [0, 1]");
}

/// The metric plane of PCL's (a, b, c, d) with a·x + b·y + c·z + d = 0; false for a plane through the camera.
bool toMetric(const Eigen::Vector4d& coefficients, MetricPlane& plane)
{
  const double norm = coefficients.head<3>().norm();
  if (!(norm > 0.0) || !std::isfinite(coefficients[3]))
    return false;
  const double d = coefficients[3] / norm;
  if (std::abs(d) < 1e-6)
    return false;
  // n·X = -d: flip the normal so that the distance is positive (it then points from the camera to the plane).
  plane.normal = (d < 0.0 ? 1.0 : -1.0) * coefficients.head<3>() / norm;
  plane.distance_m = std::abs(d);
  return true;
}

/// Accumulates the planes one by one: each plane's pixels, in order; a later plane takes over a pixel.
class LabelBuilder
{
public:
  LabelBuilder(const cv::Size& size, const StereoCalibration& calibration, BaselineSegmentation& out)
      : calibration_(calibration), out_(out)
  {
    out_.labels = cv::Mat::zeros(size, CV_16UC1);
  }

  void add(const Eigen::Vector4d& coefficients, const pcl::Indices& pixels)
  {
    MetricPlane metric;
    if (pixels.empty() || !toMetric(coefficients, metric) || out_.planes.size() >= 65535)
      return;
    out_.metric.push_back(metric);
    out_.planes.push_back(Plane::fromMetric(metric, calibration_));
    const auto label = static_cast<std::uint16_t>(out_.planes.size());
    auto* labels = out_.labels.ptr<std::uint16_t>();
    for (const pcl::index_t p : pixels)
      labels[p] = label;
  }

  /// Counts the pixels each plane kept.
  void finish()
  {
    out_.pixels.assign(out_.planes.size(), 0);
    const auto* labels = out_.labels.ptr<std::uint16_t>();
    for (std::size_t p = 0; p < out_.labels.total(); ++p)
      if (labels[p])
        ++out_.pixels[labels[p] - 1];
  }

private:
  const StereoCalibration& calibration_;
  BaselineSegmentation& out_;
};

}  // namespace

void PclPlaneBaseline::Options::validate() const
{
  requirePositive(max_depth_change_factor, "max_depth_change_factor");
  requirePositive(normal_smoothing_px, "normal_smoothing_px");
  requireFraction(organized_min_inliers_fraction, "organized_min_inliers_fraction");
  if (!(organized_angular_threshold_deg > 0.0 && organized_angular_threshold_deg < 90.0))
    throw InputError("PclPlaneBaseline::Options: organized_angular_threshold_deg must be in (0, 90)");
  requirePositive(organized_distance_threshold_m, "organized_distance_threshold_m");
  requirePositive(organized_max_curvature, "organized_max_curvature");
  requirePositive(sac_distance_threshold_m, "sac_distance_threshold_m");
  requireFraction(sac_normal_distance_weight, "sac_normal_distance_weight");
  if (sac_max_iterations < 1)
    throw InputError("PclPlaneBaseline::Options: sac_max_iterations must be positive");
  requireFraction(sac_min_inliers_fraction, "sac_min_inliers_fraction");
  if (sac_max_planes < 1)
    throw InputError("PclPlaneBaseline::Options: sac_max_planes must be positive");
}

PclPlaneBaseline::Options PclPlaneBaseline::Options::organized()
{
  return Options{};
}

PclPlaneBaseline::Options PclPlaneBaseline::Options::sacNormals()
{
  Options options;
  options.method = Method::SacNormalPlane;
  return options;
}

PclPlaneBaseline::PclPlaneBaseline(const Options& options) : options_(options)
{
  options_.validate();
}

BaselineSegmentation PclPlaneBaseline::segment(const cv::Mat& disparity_px, const StereoCalibration& calibration) const
{
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError("PclPlaneBaseline::segment: the disparity must be a non-empty CV_32FC1 map");
  calibration.validate("PclPlaneBaseline::segment: calibration");
  BaselineSegmentation out;
  LabelBuilder labels(disparity_px.size(), calibration, out);
  if (countValidDisparities(disparity_px) == 0) {
    labels.finish();
    return out;
  }
  const auto cloud = std::make_shared<Cloud>(metricCloudFromDisparity(disparity_px, calibration));
  const auto pixels = static_cast<double>(disparity_px.total());

  Clock::time_point start = Clock::now();
  auto normals = std::make_shared<Normals>();
  {
    pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
    estimator.setNormalEstimationMethod(estimator.COVARIANCE_MATRIX);
    estimator.setMaxDepthChangeFactor(static_cast<float>(options_.max_depth_change_factor));
    estimator.setNormalSmoothingSize(static_cast<float>(options_.normal_smoothing_px));
    estimator.setInputCloud(cloud);
    estimator.compute(*normals);
  }
  out.normals_ms = msSince(start);

  start = Clock::now();
  if (options_.method == Method::OrganizedMultiPlane) {
    pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> segmentation;
    segmentation.setMinInliers(static_cast<unsigned>(std::lround(options_.organized_min_inliers_fraction * pixels)));
    segmentation.setAngularThreshold(pcl::deg2rad(options_.organized_angular_threshold_deg));
    segmentation.setDistanceThreshold(options_.organized_distance_threshold_m);
    segmentation.setMaximumCurvature(options_.organized_max_curvature);
    segmentation.setInputNormals(normals);
    segmentation.setInputCloud(cloud);
    std::vector<pcl::ModelCoefficients> coefficients;
    std::vector<pcl::PointIndices> inliers, label_indices;
    std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> centroids;
    std::vector<Eigen::Matrix3f, Eigen::aligned_allocator<Eigen::Matrix3f>> covariances;
    auto region_labels = std::make_shared<pcl::PointCloud<pcl::Label>>();
    segmentation.segment(coefficients, inliers, centroids, covariances, *region_labels, label_indices);
    if (!coefficients.empty()) {
      // Which region label is which plane, before refine() grows the planes' regions into their neighbours.
      std::vector<int> plane_of_region(label_indices.size(), -1);
      for (std::size_t i = 0; i < inliers.size(); ++i)
        if (!inliers[i].indices.empty()) {
          const std::uint32_t region = (*region_labels)[inliers[i].indices.front()].label;
          if (region < plane_of_region.size())
            plane_of_region[region] = static_cast<int>(i);
        }
      segmentation.refine(coefficients, inliers, region_labels, label_indices);
      // Each pixel goes to the plane of its final region (refine() relabels the pixels it grows over).
      std::vector<pcl::Indices> pixels_of(coefficients.size());
      for (std::size_t p = 0; p < region_labels->size(); ++p) {
        const std::uint32_t region = (*region_labels)[p].label;
        if (region < plane_of_region.size() && plane_of_region[region] >= 0 && std::isfinite((*cloud)[p].z))
          pixels_of[plane_of_region[region]].push_back(static_cast<pcl::index_t>(p));
      }
      for (std::size_t i = 0; i < coefficients.size(); ++i) {
        const auto& v = coefficients[i].values;
        labels.add(Eigen::Vector4d(v[0], v[1], v[2], v[3]), pixels_of[i]);
      }
    }
  } else {
    const auto min_inliers = static_cast<std::size_t>(std::ceil(options_.sac_min_inliers_fraction * pixels));
    auto remaining = std::make_shared<pcl::Indices>();
    for (std::size_t i = 0; i < cloud->size(); ++i)
      if (std::isfinite((*cloud)[i].z) && std::isfinite((*normals)[i].normal_x))
        remaining->push_back(static_cast<pcl::index_t>(i));
    int found = 0;
    while (found < options_.sac_max_planes && remaining->size() >= std::max<std::size_t>(min_inliers, 3)) {
      pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> segmentation;
      segmentation.setModelType(pcl::SACMODEL_NORMAL_PLANE);
      segmentation.setMethodType(pcl::SAC_RANSAC);
      segmentation.setDistanceThreshold(options_.sac_distance_threshold_m);
      segmentation.setNormalDistanceWeight(options_.sac_normal_distance_weight);
      segmentation.setMaxIterations(options_.sac_max_iterations);
      segmentation.setOptimizeCoefficients(true);
      segmentation.setNumberOfThreads(kPclSerial);
      segmentation.setInputCloud(cloud);
      segmentation.setInputNormals(normals);
      segmentation.setIndices(remaining);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      segmentation.segment(inliers, coefficients);
      if (inliers.indices.size() < std::max<std::size_t>(min_inliers, 1) || coefficients.values.size() != 4)
        break;
      ++found;
      const auto& v = coefficients.values;
      labels.add(Eigen::Vector4d(v[0], v[1], v[2], v[3]), inliers.indices);
      std::sort(inliers.indices.begin(), inliers.indices.end());
      auto rest = std::make_shared<pcl::Indices>();
      rest->reserve(remaining->size() - inliers.indices.size());
      std::set_difference(remaining->begin(), remaining->end(), inliers.indices.begin(), inliers.indices.end(),
                          std::back_inserter(*rest));
      remaining = rest;
    }
  }
  out.segmentation_ms = msSince(start);
  labels.finish();
  return out;
}

std::string toString(PclPlaneBaseline::Method method)
{
  return method == PclPlaneBaseline::Method::OrganizedMultiPlane ? "pcl-omps" : "pcl-sac";
}

}  // namespace facade
