#pragma once
/// \file pcd_io.h
/// \brief Reading PCD files (library facade_pcd, target facade::pcd): apart from the core library because PCL's io
/// module loads VTK and some 60 more shared libraries, which a robot that never reads a PCD file should not pay for
/// at start-up. Writing is in the core (pcd_writer.h, included here).
///
/// Errors name the path: facade::IoError when a file cannot be read, facade::InputError when it reads but lacks the
/// fields asked for.

#include <string>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "facade/pcd_writer.h"

namespace facade {

/// \brief Reads an organised or unorganised PCD holding at least x, y, z.
pcl::PointCloud<pcl::PointXYZ> readPcdXYZ(const std::string& path);

}  // namespace facade
