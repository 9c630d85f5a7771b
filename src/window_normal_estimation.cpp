#include "facade/impl/window_normal_estimation.hpp"

#include <pcl/point_types.h>

template class facade::WindowNormalEstimation<pcl::PointXYZ, pcl::Normal>;
template class facade::WindowNormalEstimation<pcl::PointXYZ, pcl::PointNormal>;
