#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "facade/plane.h"
#include "facade/uvd_cloud.h"
#include "facade/window_normal_estimation.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Estimator = facade::WindowNormalEstimation<pcl::PointXYZ, pcl::Normal>;
const float kNaN = std::numeric_limits<float>::quiet_NaN();

// Left half (u < 30) on plane A, right half on plane B.
cv::Mat twoPlanes(const facade::Plane& a, const facade::Plane& b, int width = 60, int height = 40)
{
  cv::Mat d(height, width, CV_32FC1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      d.at<float>(v, u) = static_cast<float>((u < width / 2 ? a : b).disparityAt(u, v));
  return d;
}

pcl::PointCloud<pcl::Normal> estimate(const Cloud::ConstPtr& cloud, const pcl::Indices& indices, int window = 5)
{
  Estimator estimator;
  estimator.setInputCloud(cloud);
  estimator.setIndices(std::make_shared<pcl::Indices>(indices));
  estimator.setWindowSize(window);
  pcl::PointCloud<pcl::Normal> normals;
  estimator.compute(normals);
  return normals;
}

double angleTo(const pcl::Normal& n, const Eigen::Vector3d& expected)
{
  return facade::dihedralAngleDeg(n.getNormalVector3fMap().cast<double>(), expected);
}

TEST(WindowNormalEstimation, RecoversPlaneNormalWithDepthScale)
{
  const facade::Plane plane(0.3, -0.2, 40.0);
  for (double depth_scale : {1.0, 4.0}) {
    const cv::Mat d = twoPlanes(plane, plane);
    const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(d, depth_scale));
    const auto normals = estimate(cloud, {0, 45, 10 * 60 + 20, 39 * 60 + 59});
    ASSERT_EQ(normals.size(), 4u);
    const Eigen::Vector3d expected = plane.uvdNormal(depth_scale);
    for (const auto& n : normals) {
      EXPECT_LT(angleTo(n, expected), 1e-3);
      EXPECT_GT(n.normal_z, 0.0f);            // oriented like Plane::uvdNormal
      EXPECT_NEAR(n.curvature, 0.0f, 1e-6f);  // a plane has no curvature
    }
  }
}

TEST(WindowNormalEstimation, CompactOutputFollowsIndexOrder)
{
  // Output i belongs to index i: alternate between the two halves and check each normal against its own plane.
  const facade::Plane a(0.4, 0.0, 20.0), b(-0.4, 0.1, 50.0);
  const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(twoPlanes(a, b)));
  const pcl::Indices indices = {20 * 60 + 50, 20 * 60 + 5, 5 * 60 + 45, 30 * 60 + 10, 30 * 60 + 10};
  const auto normals = estimate(cloud, indices);
  ASSERT_EQ(normals.size(), indices.size());
  EXPECT_EQ(normals.width, indices.size());
  EXPECT_EQ(normals.height, 1u);
  for (std::size_t i = 0; i < indices.size(); ++i) {
    const int u = indices[i] % 60;
    EXPECT_LT(angleTo(normals[i], (u < 30 ? a : b).uvdNormal(1.0)), 1e-3) << "output " << i;
  }
}

TEST(WindowNormalEstimation, NaNOnlyNeighbourhoodGivesNaNNormal)
{
  cv::Mat d(20, 20, CV_32FC1, cv::Scalar(kNaN));
  d.at<float>(10, 10) = 5.0f;  // alone in its window
  for (int u = 0; u < 20; ++u)
    d.at<float>(2, u) = 5.0f + 0.1f * u;  // a single row: collinear, no plane
  for (int v = 14; v < 20; ++v)
    for (int u = 14; u < 20; ++u)
      d.at<float>(v, u) = 7.0f;
  const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(d));
  const auto normals = estimate(cloud, {10 * 20 + 10, 2 * 20 + 10, 0, 17 * 20 + 17});
  ASSERT_EQ(normals.size(), 4u);
  EXPECT_FALSE(normals.is_dense);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isnan(normals[i].normal_x)) << i;
    EXPECT_TRUE(std::isnan(normals[i].curvature)) << i;
  }
  EXPECT_LT(angleTo(normals[3], Eigen::Vector3d::UnitZ()), 1e-4);
}

TEST(WindowNormalEstimation, MinNeighboursIsHonoured)
{
  cv::Mat d(10, 10, CV_32FC1, cv::Scalar(kNaN));
  const int us[] = {3, 4, 5, 3, 5};
  const int vs[] = {3, 4, 3, 5, 5};
  for (int i = 0; i < 5; ++i)
    d.at<float>(vs[i], us[i]) = 9.0f;
  const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(d));
  Estimator estimator;
  estimator.setInputCloud(cloud);
  estimator.setIndices(std::make_shared<pcl::Indices>(pcl::Indices{44}));
  pcl::PointCloud<pcl::Normal> normals;
  estimator.setMinNeighbours(5);
  estimator.compute(normals);
  EXPECT_TRUE(std::isfinite(normals[0].normal_x));
  estimator.setMinNeighbours(6);
  estimator.compute(normals);
  EXPECT_TRUE(std::isnan(normals[0].normal_x));
}

TEST(WindowNormalEstimation, WindowSizeChangesTheNeighbourhood)
{
  // A step 3 px away from the query point: invisible to a 5×5 window, visible to a 9×9 one.
  cv::Mat d(30, 30, CV_32FC1, cv::Scalar(10.0f));
  d(cv::Rect(18, 0, 12, 30)).setTo(20.0f);
  const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(d));
  const int index = 15 * 30 + 15;
  EXPECT_LT(angleTo(estimate(cloud, {index}, 5)[0], Eigen::Vector3d::UnitZ()), 1e-4);
  EXPECT_GT(angleTo(estimate(cloud, {index}, 9)[0], Eigen::Vector3d::UnitZ()), 1.0);
}

TEST(WindowNormalEstimation, RefusesUnorganisedCloudAndBadWindow)
{
  auto unorganised = std::make_shared<Cloud>();
  for (int i = 0; i < 50; ++i)
    unorganised->push_back(pcl::PointXYZ(static_cast<float>(i % 7), static_cast<float>(i / 7), 1.0f));
  Estimator estimator;
  estimator.setInputCloud(unorganised);
  pcl::PointCloud<pcl::Normal> normals;
  normals.resize(3);
  estimator.compute(normals);
  EXPECT_TRUE(normals.empty());

  const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(cv::Mat(10, 10, CV_32FC1, 3.0f)));
  for (int bad_window : {4, 1, -3}) {
    estimator.setInputCloud(cloud);
    estimator.setWindowSize(bad_window);
    normals.resize(3);
    estimator.compute(normals);
    EXPECT_TRUE(normals.empty()) << bad_window;
  }
}

TEST(WindowNormalEstimation, WholeCloudWithoutIndicesKeepsOrganisation)
{
  const auto cloud = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(cv::Mat(12, 16, CV_32FC1, 3.0f)));
  Estimator estimator;
  estimator.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointNormal> normals;
  facade::WindowNormalEstimation<pcl::PointXYZ, pcl::PointNormal> with_points;
  with_points.setInputCloud(cloud);
  with_points.compute(normals);
  EXPECT_EQ(normals.width, 16u);
  EXPECT_EQ(normals.height, 12u);
  EXPECT_TRUE(normals.is_dense);
  EXPECT_NEAR(normals.at(0, 0).normal_z, 1.0f, 1e-6f);  // corner: partial window, still a plane
}

}  // namespace
