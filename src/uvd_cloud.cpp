#include "facade/uvd_cloud.h"

#include <cmath>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "facade/errors.h"

namespace facade {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void requireDisparityMap(const cv::Mat& disparity_px, const char* caller)
{
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError(std::string(caller) + ": disparity must be a non-empty CV_32FC1 map in pixels");
}

/// PCL calls a cloud of height 1 unorganised: a one-row map has no organised cloud.
void requireTwoRows(const cv::Mat& disparity_px, const char* caller)
{
  if (disparity_px.rows < 2)
    throw InputError(std::string(caller) + ": the disparity map is " + std::to_string(disparity_px.cols) +
                     "x1; an organised cloud needs at least 2 rows");
}

void requireOrganised(const pcl::PointCloud<pcl::PointXYZ>& cloud, const char* caller)
{
  if (!cloud.isOrganized() || cloud.empty())
    throw InputError(std::string(caller) + ": the cloud is not organised (height " + std::to_string(cloud.height) +
                     "); an image-lattice cloud with width = W and height = H is required");
}

pcl::PointCloud<pcl::PointXYZ> organisedLike(const cv::Mat& map)
{
  pcl::PointCloud<pcl::PointXYZ> cloud(static_cast<std::uint32_t>(map.cols), static_cast<std::uint32_t>(map.rows));
  cloud.is_dense = false;
  return cloud;
}

}  // namespace

pcl::PointCloud<pcl::PointXYZ> uvdCloudFromDisparity(const cv::Mat& disparity_px, double depth_scale)
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  uvdCloudFromDisparity(disparity_px, depth_scale, cloud);
  return cloud;
}

void uvdCloudFromDisparity(const cv::Mat& disparity_px, double depth_scale, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  requireDisparityMap(disparity_px, "uvdCloudFromDisparity");
  requireTwoRows(disparity_px, "uvdCloudFromDisparity");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    throw InputError("uvdCloudFromDisparity: depth_scale must be finite and > 0");
  cloud.resize(static_cast<pcl::uindex_t>(disparity_px.cols), static_cast<pcl::uindex_t>(disparity_px.rows));
  cloud.is_dense = false;
  const float scale = static_cast<float>(depth_scale);
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* row = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      pcl::PointXYZ& p = cloud.at(u, v);
      if (isValidDisparity(row[u]))
        p = pcl::PointXYZ(static_cast<float>(u), static_cast<float>(v), -scale * row[u]);
      else
        p = pcl::PointXYZ(kNaN, kNaN, kNaN);
    }
  }
}

cv::Mat disparityFromUvdCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale)
{
  cv::Mat disparity;
  disparityFromUvdCloud(cloud, depth_scale, disparity);
  return disparity;
}

void disparityFromUvdCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale, cv::Mat& disparity)
{
  requireOrganised(cloud, "disparityFromUvdCloud");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    throw InputError("disparityFromUvdCloud: depth_scale must be finite and > 0");
  disparity.create(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_32FC1);
  // A NaN or infinite z gives a NaN or infinite d, which isValidDisparity() refuses: no test of z needed.
  for (int v = 0; v < disparity.rows; ++v) {
    const pcl::PointXYZ* points = &cloud.at(0, v);
    float* row = disparity.ptr<float>(v);
    int u = 0;
#if defined(__SSE2__)
    // Two pixels at a time: the same double division and rounding to float, and isValidDisparity() as
    // 0 < d <= FLT_MAX (false for NaN and both infinities).
    const __m128d scale = _mm_set1_pd(depth_scale);
    const __m128 zero = _mm_setzero_ps(), largest = _mm_set1_ps(std::numeric_limits<float>::max());
    const __m128 invalid = _mm_set1_ps(kNaN);
    const __m128d negate = _mm_set1_pd(-0.0);
    for (; u + 2 <= disparity.cols; u += 2) {
      // The two points' z (each point is x, y, z and a padding float), then to double and negated.
      const __m128 first = _mm_loadu_ps(&points[u].x), second = _mm_loadu_ps(&points[u + 1].x);
      const __m128d minus_z = _mm_xor_pd(_mm_cvtps_pd(_mm_unpackhi_ps(first, second)), negate);
      const __m128 d = _mm_cvtpd_ps(_mm_div_pd(minus_z, scale));
      const __m128 valid = _mm_and_ps(_mm_cmpgt_ps(d, zero), _mm_cmple_ps(d, largest));
      _mm_storel_pi(reinterpret_cast<__m64*>(row + u), _mm_or_ps(_mm_and_ps(valid, d), _mm_andnot_ps(valid, invalid)));
    }
#endif
    for (; u < disparity.cols; ++u) {
      const auto d = static_cast<float>(-points[u].z / depth_scale);
      row[u] = isValidDisparity(d) ? d : kNaN;
    }
  }
}

pcl::PointCloud<pcl::PointXYZ> metricCloudFromDisparity(const cv::Mat& disparity_px,
                                                        const StereoCalibration& calibration)
{
  requireDisparityMap(disparity_px, "metricCloudFromDisparity");
  requireTwoRows(disparity_px, "metricCloudFromDisparity");
  calibration.validate("metricCloudFromDisparity");
  pcl::PointCloud<pcl::PointXYZ> cloud = organisedLike(disparity_px);
  const double fb = calibration.focalBaseline();
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* row = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u) {
      pcl::PointXYZ& p = cloud.at(u, v);
      if (!isValidDisparity(row[u])) {
        p = pcl::PointXYZ(kNaN, kNaN, kNaN);
        continue;
      }
      const double z = fb / row[u];
      p = pcl::PointXYZ(static_cast<float>((u - calibration.cx_px) * z / calibration.focal_px),
                        static_cast<float>((v - calibration.cy_px) * z / calibration.focal_px), static_cast<float>(z));
    }
  }
  return cloud;
}

cv::Mat disparityFromMetricCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const StereoCalibration& calibration)
{
  requireOrganised(cloud, "disparityFromMetricCloud");
  calibration.validate("disparityFromMetricCloud");
  cv::Mat disparity(static_cast<int>(cloud.height), static_cast<int>(cloud.width), CV_32FC1);
  const double fb = calibration.focalBaseline();
  for (int v = 0; v < disparity.rows; ++v)
    for (int u = 0; u < disparity.cols; ++u) {
      const float z = cloud.at(u, v).z;
      disparity.at<float>(v, u) = (std::isfinite(z) && z > 0.0f) ? static_cast<float>(fb / z) : kNaN;
    }
  return disparity;
}

pcl::PointCloud<pcl::PointXYZL> labelledCloud(const pcl::PointCloud<pcl::PointXYZ>& cloud, const cv::Mat& labels)
{
  requireOrganised(cloud, "labelledCloud");
  if (labels.type() != CV_16UC1 || labels.cols != static_cast<int>(cloud.width) ||
      labels.rows != static_cast<int>(cloud.height))
    throw InputError("labelledCloud: labels must be CV_16UC1 of the cloud's width and height");
  pcl::PointCloud<pcl::PointXYZL> out(cloud.width, cloud.height);
  out.is_dense = cloud.is_dense;
  out.header = cloud.header;
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const pcl::PointXYZ& p = cloud.at(u, v);
      pcl::PointXYZL& q = out.at(u, v);
      q.x = p.x, q.y = p.y, q.z = p.z;
      q.label = labels.at<std::uint16_t>(v, u);
    }
  return out;
}

int countValidDisparities(const cv::Mat& disparity_px)
{
  requireDisparityMap(disparity_px, "countValidDisparities");
  int count = 0;
  for (int v = 0; v < disparity_px.rows; ++v) {
    const float* row = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; ++u)
      count += isValidDisparity(row[u]) ? 1 : 0;
  }
  return count;
}

}  // namespace facade
