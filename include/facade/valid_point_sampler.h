#pragma once
/// \file valid_point_sampler.h
/// \brief N uniformly random finite points of a cloud, seeded (§4.2.1: "we sample from the available points that
/// have valid disparity").

#include <cstddef>

#include <pcl/filters/filter_indices.h>

namespace facade {

/// \brief Picks `sample` points uniformly at random, without replacement, among the finite points of the input
/// (restricted to setIndices() when given). The returned indices are indices of the input cloud in increasing order,
/// so an organised cloud is walked row by row. Fewer finite points than `sample`: all of them are returned.
/// Every filter() call restarts the generator from the seed: the same input and seed give the same indices.
///
/// With setNegative(true) the filter returns the finite points that were not picked; removed indices (when
/// extracting them) are the complement of the returned ones within the considered indices.
///
/// \code
/// facade::ValidPointSampler<pcl::PointXYZ> sampler;
/// sampler.setInputCloud(uvd_cloud);   // organised (u, v, -D) cloud with NaN holes
/// sampler.setSample(2000);
/// sampler.setSeed(7);
/// pcl::Indices samples;
/// sampler.filter(samples);
/// \endcode
template <typename PointT>
class ValidPointSampler : public pcl::FilterIndices<PointT>
{
public:
  using Ptr = std::shared_ptr<ValidPointSampler<PointT>>;
  using ConstPtr = std::shared_ptr<const ValidPointSampler<PointT>>;

  static constexpr std::size_t kDefaultSample = 2000;  ///< the paper's sample size
  static constexpr unsigned kDefaultSeed = 1;

  explicit ValidPointSampler(bool extract_removed_indices = false) : pcl::FilterIndices<PointT>(extract_removed_indices)
  {
    this->filter_name_ = "ValidPointSampler";
  }

  /// \brief Number of points to pick (default 2000).
  void setSample(std::size_t sample) { sample_ = sample; }
  std::size_t getSample() const { return sample_; }

  /// \brief Seed of the std::mt19937 generator (default kDefaultSeed).
  void setSeed(unsigned seed) { seed_ = seed; }
  unsigned getSeed() const { return seed_; }

protected:
  void applyFilter(pcl::Indices& indices) override;

private:
  std::size_t sample_ = kDefaultSample;
  unsigned seed_ = kDefaultSeed;
};

}  // namespace facade
