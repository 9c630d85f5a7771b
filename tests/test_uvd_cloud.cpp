#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "facade/errors.h"
#include "facade/plane.h"
#include "facade/uvd_cloud.h"

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const facade::StereoCalibration kCalib{412.6, 0.14, 255.9, 155.8};

cv::Mat rampDisparity()
{
  cv::Mat d(4, 5, CV_32FC1);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u)
      d.at<float>(v, u) = 10.0f + 0.5f * u + 0.25f * v;
  d.at<float>(1, 2) = kNaN;
  d.at<float>(2, 3) = 0.0f;   // zero disparity is invalid
  d.at<float>(3, 0) = -4.0f;  // SGBM-style negative is invalid
  return d;
}

TEST(UvdCloud, LiftsToOrganisedCloudWithNaNHoles)
{
  const cv::Mat d = rampDisparity();
  const auto cloud = facade::uvdCloudFromDisparity(d, 2.0);
  EXPECT_EQ(cloud.width, 5u);
  EXPECT_EQ(cloud.height, 4u);
  EXPECT_FALSE(cloud.is_dense);
  const auto& p = cloud.at(4, 3);
  EXPECT_FLOAT_EQ(p.x, 4.0f);
  EXPECT_FLOAT_EQ(p.y, 3.0f);
  EXPECT_FLOAT_EQ(p.z, -2.0f * d.at<float>(3, 4));
  EXPECT_TRUE(std::isnan(cloud.at(2, 1).x));
  EXPECT_TRUE(std::isnan(cloud.at(3, 2).z));
  EXPECT_TRUE(std::isnan(cloud.at(0, 3).y));
}

TEST(UvdCloud, RoundTripWithDepthScale)
{
  const cv::Mat d = rampDisparity();
  for (double depth_scale : {1.0, 0.5, 7.0}) {
    const cv::Mat back = facade::disparityFromUvdCloud(facade::uvdCloudFromDisparity(d, depth_scale), depth_scale);
    for (int v = 0; v < d.rows; ++v)
      for (int u = 0; u < d.cols; ++u) {
        const float in = d.at<float>(v, u);
        if (std::isfinite(in) && in > 0)
          EXPECT_NEAR(back.at<float>(v, u), in, 1e-5f);
        else
          EXPECT_TRUE(std::isnan(back.at<float>(v, u)));
      }
  }
}

TEST(UvdCloud, FillingAnExistingCloudOrMapKeepsItsMemory)
{
  // The overloads that fill an existing cloud or map give what the returning ones give, whatever the target held
  // before, and keep its memory when the frame's size is the same (a frame loop's case).
  const cv::Mat d = rampDisparity();
  pcl::PointCloud<pcl::PointXYZ> cloud(9, 7);  // another size first
  cloud.is_dense = true;
  facade::uvdCloudFromDisparity(d, 2.0, cloud);
  const auto expected = facade::uvdCloudFromDisparity(d, 2.0);
  ASSERT_EQ(cloud.width, expected.width);
  ASSERT_EQ(cloud.height, expected.height);
  EXPECT_FALSE(cloud.is_dense);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_EQ(std::isnan(cloud[i].z), std::isnan(expected[i].z)) << i;
    if (!std::isnan(expected[i].z)) {
      EXPECT_EQ(cloud[i].getVector3fMap(), expected[i].getVector3fMap()) << i;
    }
  }
  const pcl::PointXYZ* points = cloud.data();
  facade::uvdCloudFromDisparity(d, 2.0, cloud);
  EXPECT_EQ(cloud.data(), points);

  cv::Mat map(2, 3, CV_8UC1, cv::Scalar(7));  // another size and type first
  facade::disparityFromUvdCloud(cloud, 2.0, map);
  const cv::Mat back = facade::disparityFromUvdCloud(cloud, 2.0);
  ASSERT_EQ(map.type(), CV_32FC1);
  ASSERT_EQ(map.size(), back.size());
  for (int v = 0; v < map.rows; ++v)
    for (int u = 0; u < map.cols; ++u) {
      const float a = map.at<float>(v, u), b = back.at<float>(v, u);
      EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << u << ", " << v;
    }
  const uchar* data = map.data;
  facade::disparityFromUvdCloud(cloud, 2.0, map);
  EXPECT_EQ(map.data, data);
}

TEST(UvdCloud, MetricBackProjectionAndInverse)
{
  // A wall at Z = 8 m gives D = fB/8 everywhere; back-projection must put every point at Z = 8 on the rays.
  cv::Mat d(6, 7, CV_32FC1, cv::Scalar(kCalib.focalBaseline() / 8.0));
  d.at<float>(0, 0) = kNaN;
  const auto cloud = facade::metricCloudFromDisparity(d, kCalib);
  ASSERT_TRUE(cloud.isOrganized());
  const auto& p = cloud.at(6, 5);
  EXPECT_NEAR(p.z, 8.0, 1e-5);
  EXPECT_NEAR(p.x, (6 - kCalib.cx_px) * 8.0 / kCalib.focal_px, 1e-5);
  EXPECT_NEAR(p.y, (5 - kCalib.cy_px) * 8.0 / kCalib.focal_px, 1e-5);
  EXPECT_TRUE(std::isnan(cloud.at(0, 0).z));
  const cv::Mat back = facade::disparityFromMetricCloud(cloud, kCalib);
  EXPECT_NEAR(back.at<float>(5, 6), d.at<float>(5, 6), 1e-4);
  EXPECT_TRUE(std::isnan(back.at<float>(0, 0)));
}

TEST(UvdCloud, MetricCloudOfAPlaneLiesOnTheMetricPlane)
{
  const facade::Plane plane(0.02, -0.005, 3.0);
  cv::Mat d(40, 60, CV_32FC1);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u)
      d.at<float>(v, u) = static_cast<float>(plane.disparityAt(u, v));
  const auto metric = plane.metric(kCalib);
  for (const auto& p : facade::metricCloudFromDisparity(d, kCalib))
    EXPECT_NEAR(metric.normal.dot(p.getVector3fMap().cast<double>()), metric.distance_m, 1e-4 * metric.distance_m);
}

TEST(UvdCloud, BadInputThrows)
{
  EXPECT_THROW(facade::uvdCloudFromDisparity(cv::Mat()), facade::InputError);
  EXPECT_THROW(facade::uvdCloudFromDisparity(cv::Mat(3, 3, CV_16UC1)), facade::InputError);
  EXPECT_THROW(facade::uvdCloudFromDisparity(cv::Mat(3, 3, CV_32FC3)), facade::InputError);
  EXPECT_THROW(facade::uvdCloudFromDisparity(cv::Mat(3, 3, CV_32FC1, cv::Scalar(1)), 0.0), facade::InputError);
  pcl::PointCloud<pcl::PointXYZ> unorganised;
  unorganised.push_back({1, 2, 3});
  EXPECT_THROW(facade::disparityFromUvdCloud(unorganised), facade::InputError);
  EXPECT_THROW(facade::disparityFromMetricCloud(unorganised, kCalib), facade::InputError);
  EXPECT_THROW(facade::metricCloudFromDisparity(cv::Mat(3, 3, CV_32FC1, cv::Scalar(1)), {0, 0.1, 0, 0}),
               facade::InputError);
  // One row has no organised cloud (PCL calls height 1 unorganised); one column has.
  EXPECT_THROW(facade::uvdCloudFromDisparity(cv::Mat(1, 500, CV_32FC1, cv::Scalar(1))), facade::InputError);
  EXPECT_THROW(facade::metricCloudFromDisparity(cv::Mat(1, 500, CV_32FC1, cv::Scalar(1)), kCalib), facade::InputError);
  EXPECT_EQ(facade::uvdCloudFromDisparity(cv::Mat(312, 1, CV_32FC1, cv::Scalar(1))).height, 312u);
}

TEST(UvdCloud, CountsValidDisparities)
{
  EXPECT_EQ(facade::countValidDisparities(rampDisparity()), 20 - 3);
  EXPECT_EQ(facade::countValidDisparities(cv::Mat(3, 3, CV_32FC1, cv::Scalar(kNaN))), 0);
}

}  // namespace

namespace {

TEST(UvdCloud, LabelledCloudCarriesLabels)
{
  const auto cloud = facade::uvdCloudFromDisparity(rampDisparity());
  cv::Mat labels(4, 5, CV_16UC1, cv::Scalar(0));
  labels.at<std::uint16_t>(2, 4) = 7;
  const auto out = facade::labelledCloud(cloud, labels);
  EXPECT_EQ(out.width, 5u);
  EXPECT_EQ(out.height, 4u);
  EXPECT_EQ(out.at(4, 2).label, 7u);
  EXPECT_FLOAT_EQ(out.at(4, 2).z, cloud.at(4, 2).z);
  EXPECT_EQ(out.at(0, 0).label, 0u);
  EXPECT_THROW(facade::labelledCloud(cloud, cv::Mat(3, 5, CV_16UC1)), facade::InputError);
  EXPECT_THROW(facade::labelledCloud(cloud, cv::Mat(4, 5, CV_8UC1)), facade::InputError);
}

}  // namespace
