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

namespace facade {

/// \brief Writes a cloud as binary PCD (fields x y z, and label; the cloud's width, height and sensor pose).
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud);
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud);

}  // namespace facade
