#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include <pcl/common/point_tests.h>

#include "facade/valid_point_sampler.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

// 40×30 organised cloud with every third point NaN.
Cloud::Ptr holeyCloud()
{
  auto cloud = std::make_shared<Cloud>(40, 30);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < cloud->size(); ++i)
    (*cloud)[i] = (i % 3 == 0) ? pcl::PointXYZ(nan, nan, nan)
                               : pcl::PointXYZ(static_cast<float>(i % 40), static_cast<float>(i / 40), -5.0f);
  cloud->is_dense = false;
  return cloud;
}

pcl::Indices sample(const Cloud::Ptr& cloud, std::size_t n, unsigned seed, bool negative = false)
{
  facade::ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(cloud);
  sampler.setSample(n);
  sampler.setSeed(seed);
  sampler.setNegative(negative);
  pcl::Indices out;
  sampler.filter(out);
  return out;
}

TEST(ValidPointSampler, PicksDistinctFinitePointsInOrder)
{
  const auto cloud = holeyCloud();
  const auto picked = sample(cloud, 200, 7);
  ASSERT_EQ(picked.size(), 200u);
  EXPECT_TRUE(std::is_sorted(picked.begin(), picked.end()));
  EXPECT_EQ(std::set<pcl::index_t>(picked.begin(), picked.end()).size(), picked.size());
  for (const auto i : picked)
    EXPECT_TRUE(pcl::isFinite((*cloud)[i])) << i;
}

TEST(ValidPointSampler, SeededAndReproducible)
{
  const auto cloud = holeyCloud();
  EXPECT_EQ(sample(cloud, 100, 3), sample(cloud, 100, 3));
  EXPECT_NE(sample(cloud, 100, 3), sample(cloud, 100, 4));
}

TEST(ValidPointSampler, FewerFinitePointsThanRequestedReturnsAll)
{
  const auto cloud = holeyCloud();
  const auto picked = sample(cloud, 100000, 1);
  EXPECT_EQ(picked.size(), 800u);  // 1200 points, 400 NaN
}

TEST(ValidPointSampler, AllNaNGivesEmpty)
{
  auto cloud = std::make_shared<Cloud>(10, 10);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (auto& p : *cloud)
    p = pcl::PointXYZ(nan, nan, nan);
  EXPECT_TRUE(sample(cloud, 10, 1).empty());
}

TEST(ValidPointSampler, UniformOverFinitePoints)
{
  // Each finite point is picked with probability 100/800 per draw: over 400 seeds every point's count should be
  // near 50 (binomial σ ≈ 6.6); a biased sampler (e.g. favouring the start) fails the quarter-count check.
  const auto cloud = holeyCloud();
  std::vector<int> counts(cloud->size(), 0);
  for (unsigned seed = 0; seed < 400; ++seed)
    for (const auto i : sample(cloud, 100, seed))
      ++counts[i];
  int first_half = 0, second_half = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (i % 3 == 0) {
      EXPECT_EQ(counts[i], 0);
      continue;
    }
    EXPECT_GT(counts[i], 20) << i;
    EXPECT_LT(counts[i], 85) << i;
    (i < counts.size() / 2 ? first_half : second_half) += counts[i];
  }
  EXPECT_NEAR(static_cast<double>(first_half) / (first_half + second_half), 0.5, 0.02);
}

TEST(ValidPointSampler, NegativeAndRemovedIndicesAreComplements)
{
  const auto cloud = holeyCloud();
  const auto picked = sample(cloud, 300, 9);
  const auto rest = sample(cloud, 300, 9, /*negative=*/true);
  EXPECT_EQ(picked.size() + rest.size(), 800u);
  std::set<pcl::index_t> all(picked.begin(), picked.end());
  all.insert(rest.begin(), rest.end());
  EXPECT_EQ(all.size(), 800u);

  facade::ValidPointSampler<pcl::PointXYZ> sampler(/*extract_removed_indices=*/true);
  sampler.setInputCloud(cloud);
  sampler.setSample(300);
  sampler.setSeed(9);
  pcl::Indices out;
  sampler.filter(out);
  EXPECT_EQ(out, picked);
  EXPECT_EQ(sampler.getRemovedIndices()->size(), cloud->size() - 300);
}

TEST(ValidPointSampler, RespectsInputIndices)
{
  const auto cloud = holeyCloud();
  auto subset = std::make_shared<pcl::Indices>();
  for (pcl::index_t i = 0; i < 120; ++i)  // the first three rows
    subset->push_back(i);
  facade::ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(cloud);
  sampler.setIndices(subset);
  sampler.setSample(1000);
  pcl::Indices out;
  sampler.filter(out);
  EXPECT_EQ(out.size(), 80u);
  EXPECT_LT(out.back(), 120);
}

TEST(ValidPointSampler, EveryIndexGivenSamplesAsNoIndices)
{
  // Without setIndices() the points are walked directly; with every index given, through the list: the same
  // finite points in the same order, so the same sample for a seed.
  const auto cloud = holeyCloud();
  auto every = std::make_shared<pcl::Indices>(cloud->size());
  for (std::size_t i = 0; i < every->size(); ++i)
    (*every)[i] = static_cast<pcl::index_t>(i);
  for (const unsigned seed : {1u, 5u, 11u}) {
    facade::ValidPointSampler<pcl::PointXYZ> sampler;
    sampler.setInputCloud(cloud);
    sampler.setIndices(every);
    sampler.setSample(150);
    sampler.setSeed(seed);
    pcl::Indices out;
    sampler.filter(out);
    EXPECT_EQ(out, sample(cloud, 150, seed)) << seed;
  }
}

TEST(ValidPointSampler, APointWithAnyNonFiniteCoordinateIsNotPicked)
{
  auto cloud = std::make_shared<Cloud>(6, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  (*cloud)[0] = pcl::PointXYZ(nan, 0.0f, -1.0f);
  (*cloud)[1] = pcl::PointXYZ(1.0f, inf, -1.0f);
  (*cloud)[2] = pcl::PointXYZ(2.0f, 0.0f, -inf);
  (*cloud)[3] = pcl::PointXYZ(3.0f, 0.0f, -1.0f);
  (*cloud)[4] = pcl::PointXYZ(4.0f, 0.0f, nan);
  (*cloud)[5] = pcl::PointXYZ(5.0f, 0.0f, -2.0f);
  EXPECT_EQ(sample(cloud, 10, 1), (pcl::Indices{3, 5}));
}

}  // namespace
