#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <pcl/common/point_tests.h>

#include "facade/valid_point_sampler.h"

namespace facade {

template <typename PointT>
void ValidPointSampler<PointT>::applyFilter(pcl::Indices& indices)
{
  indices.clear();
  this->removed_indices_->clear();

  // Compacted without a branch per point: every index is written, and the count moves on past the finite ones
  // (valid and invalid pixels interleave in a disparity map, so the branch would mispredict). The list is not
  // zeroed first, and without setIndices() the points are walked directly, not through PCL's list of all indices.
  const std::size_t considered = this->indices_->size();
  const std::unique_ptr<pcl::index_t[]> storage(new pcl::index_t[considered]);
  pcl::index_t* const finite = storage.get();
  std::size_t count = 0;
  if (this->fake_indices_ && considered == this->input_->size()) {
    const PointT* points = this->input_->points.data();
    for (std::size_t i = 0; i < considered; ++i) {
      finite[count] = static_cast<pcl::index_t>(i);
      count += static_cast<std::size_t>(pcl::isFinite(points[i]));
    }
  } else {
    for (const auto index : *this->indices_) {
      finite[count] = index;
      count += static_cast<std::size_t>(pcl::isFinite((*this->input_)[index]));
    }
  }

  // Partial Fisher-Yates: the first `pick` entries become a uniform sample without replacement.
  const std::size_t pick = std::min(sample_, count);
  std::mt19937 generator(seed_);
  for (std::size_t i = 0; i < pick; ++i) {
    std::uniform_int_distribution<std::size_t> draw(i, count - 1);
    std::swap(finite[i], finite[draw(generator)]);
  }
  pcl::index_t* const split = finite + pick;
  if (this->negative_) {
    std::sort(split, finite + count);
    indices.assign(split, finite + count);
  } else {
    std::sort(finite, split);
    indices.assign(finite, split);
  }

  if (this->extract_removed_indices_) {
    // Everything considered but not returned: the non-finite points and the other side of the split.
    pcl::Indices kept = indices;
    std::sort(kept.begin(), kept.end());
    pcl::Indices considered = *this->indices_;
    std::sort(considered.begin(), considered.end());
    std::set_difference(considered.begin(), considered.end(), kept.begin(), kept.end(),
                        std::back_inserter(*this->removed_indices_));
  }
}

}  // namespace facade
