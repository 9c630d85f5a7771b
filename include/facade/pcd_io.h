#pragma once
/// \file pcd_io.h
/// \brief Writing and reading PCD files (library facade_pcd, target facade::pcd): apart from the core library
/// because PCL's io module loads VTK and some 60 more shared libraries, which a robot that never writes a PCD file
/// should not pay for at start-up.
///
/// The writers write through facade::writeAtomically (io.h): a failed write leaves no partial file under the
/// target name. Errors name the path: facade::IoError when a file cannot be written or read, facade::InputError when
/// it reads but lacks the fields asked for.

#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace facade {

/// \brief Writes a cloud as binary PCD.
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZL>& cloud);
void writePcd(const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& cloud);

/// \brief Reads an organised or unorganised PCD holding at least x, y, z.
pcl::PointCloud<pcl::PointXYZ> readPcdXYZ(const std::string& path);

}  // namespace facade
