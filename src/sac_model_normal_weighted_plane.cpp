#include "facade/impl/sac_model_normal_weighted_plane.hpp"

#include <pcl/point_types.h>

template class facade::SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>;
template class facade::SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::PointNormal>;
