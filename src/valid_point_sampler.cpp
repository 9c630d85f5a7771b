#include "facade/impl/valid_point_sampler.hpp"

#include <pcl/point_types.h>

template class facade::ValidPointSampler<pcl::PointXYZ>;
template class facade::ValidPointSampler<pcl::PointXYZL>;
