// Uses the installed headers and the three libraries: a PCL-style class and a plane conversion (facade::facade), a
// PCD file written and read back (facade::pcd), a building F-score (facade::evaluation).
#include <cmath>
#include <iostream>
#include <memory>

#include <cstdio>
#include <string>

#include <facade/evaluation.h>
#include <facade/pcd_io.h>
#include <facade/plane.h>
#include <facade/uvd_cloud.h>
#include <facade/window_normal_estimation.h>

int main()
{
  cv::Mat disparity(20, 30, CV_32FC1, cv::Scalar(8.0f));
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(facade::uvdCloudFromDisparity(disparity));
  facade::WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setInputCloud(cloud);
  pcl::PointCloud<pcl::Normal> normals;
  estimator.compute(normals);
  const facade::StereoCalibration calibration{412.6, 0.14, 255.9, 155.8};
  const double distance = facade::Plane(0, 0, 8.0).metric(calibration).distance_m;
  const std::string pcd = "consumer_cloud.pcd";
  facade::writePcd(pcd, *cloud);
  const std::size_t read_back = facade::readPcdXYZ(pcd).size();
  std::remove(pcd.c_str());
  facade::ConfusionMatrix matrix;
  matrix.add(cv::Mat(2, 2, CV_8UC1, cv::Scalar(255)), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255)));
  std::cout << "normal_z " << normals[0].normal_z << " distance " << distance << " pcd " << read_back << " F "
            << matrix.fScore();
  return (normals.size() == 600 && std::abs(normals[0].normal_z - 1.0f) < 1e-6f &&
          std::abs(distance - 412.6 * 0.14 / 8.0) < 1e-9 && read_back == 600 && matrix.fScore() == 1.0)
             ? 0
             : 1;
}
