#pragma once
/// \file pcd_writer.h
/// \brief Writing binary PCD files, in the core library: the bytes pcl::io::savePCDFileBinary writes, without PCL's
/// io module (which loads VTK and some 60 more shared libraries at an app's start). Reading PCD files stays in
/// facade_pcd (pcd_io.h).
///
/// The writers write through facade::writeAtomically (io.h): a failed write leaves no partial file under the target
/// name; facade::IoError names the path.

#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <opencv2/core/mat.hpp>

namespace facade {

/// \brief Writes a cloud as binary PCD (fields x y z, and label; the cloud's width, height and sensor pose).
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud);
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud);
/// \brief The organised \p cloud with the CV_16UC1 \p labels (same W×H) as a labelled PCD (x y z label): the bytes
/// writePcd(path, labelledCloud(cloud, labels)) writes, streamed row by row (neither the labelled cloud nor the file
/// is held in memory). facade::InputError for an unorganised cloud or labels of another size or type.
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud, const cv::Mat& labels);

}  // namespace facade
