#pragma once

#include <algorithm>
#include <cmath>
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
  // (valid and invalid pixels interleave in a disparity map, so the branch would mispredict).
  pcl::Indices finite(this->indices_->size());
  std::size_t count = 0;
  for (const auto index : *this->indices_) {
    finite[count] = index;
    count += static_cast<std::size_t>(pcl::isFinite((*this->input_)[index]));
  }
  finite.resize(count);

  // Partial Fisher-Yates: the first `pick` entries become a uniform sample without replacement.
  const std::size_t pick = std::min(sample_, finite.size());
  std::mt19937 generator(seed_);
  for (std::size_t i = 0; i < pick; ++i) {
    std::uniform_int_distribution<std::size_t> draw(i, finite.size() - 1);
    std::swap(finite[i], finite[draw(generator)]);
  }
  const auto split = finite.begin() + static_cast<std::ptrdiff_t>(pick);
  if (this->negative_) {
    std::sort(split, finite.end());
    indices.assign(split, finite.end());
  } else {
    std::sort(finite.begin(), split);
    indices.assign(finite.begin(), split);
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
