#include "facade/aggregation.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/synthetic_scene.h"
#include "test_support.h"

namespace facade {
namespace {

cv::Mat noisyGray(cv::Size size, unsigned seed)
{
  cv::Mat gray(size, CV_8UC1);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 255);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u)
      gray.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(value(rng));
  return gray;
}

// Checks every structural invariant of one hierarchy against the pixels of \p statistic (CV_32F).
void expectConsistent(const AggregateHierarchy& h, const cv::Mat& statistic, int max_children)
{
  const int n = h.width * h.height;
  int finer_size = n;
  for (int l = 0; l < h.levelCount(); ++l) {
    SCOPED_TRACE("level " + std::to_string(l));
    const AggregateLevel& level = h.levels[l];
    const int count = level.size();
    ASSERT_EQ(level.children_offsets.size(), static_cast<std::size_t>(count) + 1);
    ASSERT_EQ(level.neighbour_offsets.size(), static_cast<std::size_t>(count) + 1);
    ASSERT_EQ(level.node_of_pixel.type(), CV_32SC1);

    // The children partition the finer level: each finer node in exactly one aggregate, at most 1/τ per aggregate.
    std::vector<int> owner(finer_size, -1);
    for (int a = 0; a < count; ++a) {
      ASSERT_GE(level.childCount(a), 1);
      ASSERT_LE(level.childCount(a), max_children);
      for (int c = level.children_offsets[a]; c < level.children_offsets[a + 1]; ++c) {
        const int child = level.children[c];
        ASSERT_GE(child, 0);
        ASSERT_LT(child, finer_size);
        ASSERT_EQ(owner[child], -1) << "node " << child << " in two aggregates";
        owner[child] = a;
      }
    }
    for (int i = 0; i < finer_size; ++i)
      ASSERT_GE(owner[i], 0) << "finer node " << i << " in no aggregate";

    // Every pixel in exactly one aggregate, the one its finer node went to; mass and mean statistic from the pixels.
    std::vector<double> pixels(count, 0.0), sum(count, 0.0);
    for (int v = 0; v < h.height; ++v)
      for (int u = 0; u < h.width; ++u) {
        const int node = level.node_of_pixel.at<int>(v, u);
        ASSERT_GE(node, 0);
        ASSERT_LT(node, count);
        const int finer = l == 0 ? v * h.width + u : h.levels[l - 1].node_of_pixel.at<int>(v, u);
        ASSERT_EQ(owner[finer], node);
        pixels[node] += 1.0;
        sum[node] += statistic.at<float>(v, u);
      }
    double total_mass = 0.0;
    for (int a = 0; a < count; ++a) {
      EXPECT_EQ(level.mass[a], pixels[a]);
      EXPECT_NEAR(level.statistic[a], sum[a] / pixels[a], 1e-9 * (1.0 + std::abs(level.statistic[a])));
      total_mass += level.mass[a];
    }
    EXPECT_EQ(total_mass, n);

    // Adjacency: exactly the aggregate pairs that share a 4-connected pixel edge, symmetric and ascending.
    std::set<std::pair<int, int>> touching;
    for (int v = 0; v < h.height; ++v)
      for (int u = 0; u < h.width; ++u) {
        const int a = level.node_of_pixel.at<int>(v, u);
        if (u + 1 < h.width && level.node_of_pixel.at<int>(v, u + 1) != a)
          touching.insert(std::minmax(a, level.node_of_pixel.at<int>(v, u + 1)));
        if (v + 1 < h.height && level.node_of_pixel.at<int>(v + 1, u) != a)
          touching.insert(std::minmax(a, level.node_of_pixel.at<int>(v + 1, u)));
      }
    std::size_t listed = 0;
    for (int a = 0; a < count; ++a)
      for (int k = level.neighbour_offsets[a]; k < level.neighbour_offsets[a + 1]; ++k) {
        const int b = level.neighbours[k];
        if (k > level.neighbour_offsets[a]) {
          EXPECT_LT(level.neighbours[k - 1], b);
        }
        EXPECT_TRUE(touching.count(std::minmax(a, b))) << a << " and " << b << " listed but not touching";
        ++listed;
      }
    EXPECT_EQ(listed, 2 * touching.size());
    finer_size = count;
  }
}

TEST(MultilevelAggregation, EveryPixelInOneAggregatePerLevelAndMassesAddUp)
{
  const cv::Mat gray = noisyGray({37, 23}, 3);
  for (double tau : {0.5, 0.25, 0.2}) {
    MultilevelAggregation::Options options = MultilevelAggregation::Options::intensity();
    options.reduction_factor = tau;
    options.levels = 5;
    const AggregateHierarchy h = MultilevelAggregation(options).compute(gray);
    EXPECT_EQ(h.levelCount(), 5);
    cv::Mat statistic;
    gray.convertTo(statistic, CV_32F);
    expectConsistent(h, statistic, options.maxChildren());
  }
}

TEST(MultilevelAggregation, TheHeightFollowsTau)
{
  // On a uniform image every affinity is 1: aggregates fill up to 1/τ children, so each level shrinks by about τ
  // and never by more (at most 1/τ children each).
  const cv::Mat flat(64, 64, CV_8UC1, cv::Scalar(100));
  for (double tau : {0.5, 0.25}) {
    MultilevelAggregation::Options options = MultilevelAggregation::Options::intensity();
    options.reduction_factor = tau;
    options.levels = 4;
    const AggregateHierarchy h = MultilevelAggregation(options).compute(flat);
    double finer = 64.0 * 64.0;
    for (const AggregateLevel& level : h.levels) {
      if (finer == 1.0) {
        EXPECT_EQ(level.size(), 1);  // the top repeats once nothing is left to merge
        continue;
      }
      EXPECT_GE(level.size(), finer * tau - 1e-9);
      EXPECT_LE(level.size(), finer * tau * 2.0) << "τ = " << tau;
      finer = level.size();
    }
  }
  // 1/τ children at most: level l has at least n τ^l aggregates, so reaching a single aggregate takes log_{1/τ} n.
  MultilevelAggregation::Options options = MultilevelAggregation::Options::intensity();
  options.reduction_factor = 0.5;
  options.levels = 8;
  const AggregateHierarchy h = MultilevelAggregation(options).compute(flat);
  for (int l = 0; l < h.levelCount(); ++l)
    EXPECT_GE(h.levels[l].size(), 4096.0 * std::pow(0.5, l + 1) - 1e-9);
}

TEST(MultilevelAggregation, StrongBoundariesAreNeverCrossed)
{
  // Two flat halves 200 gray levels apart, and a disparity map with an invalid (0) block: no aggregate at any
  // level holds pixels of both sides, though the top aggregates are large.
  cv::Mat gray(40, 60, CV_8UC1, cv::Scalar(20));
  gray.colRange(25, 60).setTo(220);
  MultilevelAggregation::Options options = MultilevelAggregation::Options::intensity();
  options.levels = 6;
  const AggregateHierarchy h = MultilevelAggregation(options).compute(gray);
  for (const AggregateLevel& level : h.levels) {
    std::map<int, std::set<int>> sides;
    for (int v = 0; v < gray.rows; ++v)
      for (int u = 0; u < gray.cols; ++u)
        sides[level.node_of_pixel.at<int>(v, u)].insert(gray.at<std::uint8_t>(v, u));
    for (const auto& [node, values] : sides)
      EXPECT_EQ(values.size(), 1u) << "aggregate " << node << " crosses the step";
  }
  EXPECT_LE(h.levels.back().size(), 40 * 60 / 256);

  cv::Mat disparity(40, 60, CV_32FC1, cv::Scalar(12.0f));
  for (int v = 0; v < disparity.rows; ++v)
    for (int u = 0; u < disparity.cols; ++u)
      disparity.at<float>(v, u) = 12.0f + 0.01f * static_cast<float>(u);  // a plane: small steps everywhere
  disparity(cv::Rect(10, 5, 20, 15)).setTo(std::numeric_limits<float>::quiet_NaN());
  const cv::Mat statistic = MultilevelAggregation::disparityStatistic(disparity);
  EXPECT_EQ(statistic.at<float>(10, 15), 0.0f);
  const AggregateHierarchy hd = MultilevelAggregation(MultilevelAggregation::Options::disparity()).compute(statistic);
  for (const AggregateLevel& level : hd.levels) {
    std::map<int, std::set<bool>> validity;
    for (int v = 0; v < disparity.rows; ++v)
      for (int u = 0; u < disparity.cols; ++u)
        validity[level.node_of_pixel.at<int>(v, u)].insert(statistic.at<float>(v, u) > 0.0f);
    for (const auto& [node, kinds] : validity)
      EXPECT_EQ(kinds.size(), 1u) << "aggregate " << node << " mixes valid and invalid disparity";
  }
  expectConsistent(hd, statistic, MultilevelAggregation::Options::disparity().maxChildren());
}

TEST(MultilevelAggregation, IsDeterministicAndFollowsASceneInBothHierarchies)
{
  SyntheticSceneGenerator::Options scene_options;
  scene_options.width = 500;
  scene_options.height = 312;
  scene_options.seed = 7;
  const SyntheticScene scene = SyntheticSceneGenerator(scene_options).generate();
  const MultilevelAggregation intensity(MultilevelAggregation::Options::intensity());
  const MultilevelAggregation disparity(MultilevelAggregation::Options::disparity());
  const AggregateHierarchy a = intensity.compute(scene.left);
  const AggregateHierarchy b = intensity.compute(scene.left);
  const cv::Mat statistic = MultilevelAggregation::disparityStatistic(scene.disparity);
  const AggregateHierarchy d = disparity.compute(statistic);
  ASSERT_EQ(a.levelCount(), d.levelCount());  // §3.2: the same height
  for (int l = 0; l < a.levelCount(); ++l) {
    EXPECT_EQ(cv::countNonZero(a.levels[l].node_of_pixel != b.levels[l].node_of_pixel), 0);
    EXPECT_EQ(a.levels[l].statistic, b.levels[l].statistic);
    EXPECT_LT(a.levels[l].size(), l == 0 ? 500 * 312 : a.levels[l - 1].size()) << "level " << l << " did not merge";
  }
  cv::Mat gray;
  scene.left.convertTo(gray, CV_32F);
  expectConsistent(a, gray, intensity.options().maxChildren());
  expectConsistent(d, statistic, disparity.options().maxChildren());

  // Both hierarchies follow the building's outline: at every level their aggregates are purer (building or not)
  // than square blocks of the size a pixel's aggregate has on average (Σ m² / n: many aggregates are tiny).
  const auto purity = [&](const cv::Mat& node_of_pixel, int count) {
    std::vector<double> building(count, 0.0), mass(count, 0.0);
    for (int v = 0; v < scene.building.rows; ++v)
      for (int u = 0; u < scene.building.cols; ++u) {
        const int node = node_of_pixel.at<int>(v, u);
        mass[node] += 1.0;
        building[node] += scene.building.at<std::uint8_t>(v, u) ? 1.0 : 0.0;
      }
    double majority = 0.0;
    for (int node = 0; node < count; ++node)
      majority += std::max(building[node], mass[node] - building[node]);
    return majority / static_cast<double>(scene.building.total());
  };
  for (const AggregateHierarchy* h : {&a, &d})
    for (const AggregateLevel& level : h->levels) {
      double squares = 0.0;
      for (const double m : level.mass)
        squares += m * m;
      const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(squares / (500.0 * 312.0)))));
      cv::Mat blocks(scene.building.size(), CV_32SC1);
      const int per_row = (500 + side - 1) / side;
      for (int v = 0; v < 312; ++v)
        for (int u = 0; u < 500; ++u)
          blocks.at<int>(v, u) = (v / side) * per_row + u / side;
      const int block_count = per_row * ((312 + side - 1) / side);
      EXPECT_GT(purity(level.node_of_pixel, level.size()), purity(blocks, block_count))
          << (h == &a ? "intensity" : "disparity") << ", " << level.size() << " aggregates vs " << side << " px blocks";
      EXPECT_GT(purity(level.node_of_pixel, level.size()), 0.9);
    }
}

TEST(MultilevelAggregation, LevelImagesAreWrittenOnePerLevel)
{
  const cv::Mat gray = noisyGray({30, 20}, 5);
  const AggregateHierarchy h = MultilevelAggregation().compute(gray);
  const cv::Mat image = h.levelImage(0);
  ASSERT_EQ(image.type(), CV_8UC1);
  ASSERT_EQ(image.size(), gray.size());
  for (int v = 0; v < 20; ++v)
    for (int u = 0; u + 1 < 30; ++u)
      if (h.levels[0].node_of_pixel.at<int>(v, u) == h.levels[0].node_of_pixel.at<int>(v, u + 1)) {
        EXPECT_EQ(image.at<std::uint8_t>(v, u), image.at<std::uint8_t>(v, u + 1));
      }
  EXPECT_THROW(h.levelImage(h.levelCount()), InputError);

  const test::TempDir dir;
  writeLevelImages(h, dir.file("frame"));
  for (int l = 1; l <= h.levelCount(); ++l)
    EXPECT_TRUE(std::filesystem::exists(dir.file("frame_level" + std::to_string(l) + ".png")));
  EXPECT_THROW(writeLevelImages(h, dir.file("missing/frame")), IoError);
}

TEST(MultilevelAggregation, RejectsBadInputAndOptions)
{
  const MultilevelAggregation coarsen;
  EXPECT_THROW(coarsen.compute(cv::Mat()), InputError);
  EXPECT_THROW(coarsen.compute(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(1))), InputError);
  EXPECT_THROW(coarsen.compute(cv::Mat(4, 4, CV_64FC1, cv::Scalar(1))), InputError);
  cv::Mat nan(4, 4, CV_32FC1, cv::Scalar(1));
  nan.at<float>(2, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(coarsen.compute(nan), InputError);
  EXPECT_THROW(MultilevelAggregation::disparityStatistic(cv::Mat(3, 3, CV_8UC1)), InputError);

  MultilevelAggregation::Options options;
  options.levels = 0;
  EXPECT_THROW(MultilevelAggregation{options}, InputError);
  options = {};
  options.reduction_factor = 0.8;
  EXPECT_THROW(MultilevelAggregation{options}, InputError);
  options = {};
  options.statistic_scale = 0.0;
  EXPECT_THROW(MultilevelAggregation{options}, InputError);
  options = {};
  options.min_affinity = 1.0;
  EXPECT_THROW(MultilevelAggregation{options}, InputError);

  // A single pixel is a valid frame: one aggregate at every level.
  const AggregateHierarchy one = coarsen.compute(cv::Mat(1, 1, CV_8UC1, cv::Scalar(9)));
  for (const AggregateLevel& level : one.levels) {
    EXPECT_EQ(level.size(), 1);
    EXPECT_EQ(level.neighbourCount(0), 0);
  }
}

TEST(MultilevelAggregation, MeanOverAggregatesAndTheTopLevel)
{
  MultilevelAggregation::Options options = MultilevelAggregation::Options::intensity();
  options.levels = 3;
  const AggregateHierarchy h = MultilevelAggregation(options).compute(noisyGray(cv::Size(30, 20), 5));
  ASSERT_EQ(h.levelCount(), 3);
  EXPECT_EQ(&h.levelOrTop(2), &h.levels[1]);
  EXPECT_EQ(&h.levelOrTop(9), &h.levels[2]);  // above the top: the top
  EXPECT_THROW(h.levelOrTop(0), InputError);
  EXPECT_THROW(AggregateHierarchy().levelOrTop(1), InputError);

  cv::Mat values(20, 30, CV_32FC1);
  for (int p = 0; p < 600; ++p)
    values.ptr<float>()[p] = static_cast<float>((p * 37) % 101) / 10.0f;
  const cv::Mat mean = h.meanOverAggregates(values, 2);
  const AggregateLevel& level = h.levels[1];
  std::vector<double> sum(static_cast<std::size_t>(level.size()), 0.0);
  for (int p = 0; p < 600; ++p)
    sum[static_cast<std::size_t>(level.node_of_pixel.ptr<int>()[p])] += values.ptr<float>()[p];
  for (int p = 0; p < 600; ++p) {
    const int a = level.node_of_pixel.ptr<int>()[p];
    EXPECT_NEAR(mean.ptr<float>()[p], sum[static_cast<std::size_t>(a)] / level.mass[a], 1e-5) << "pixel " << p;
  }
  EXPECT_THROW(h.meanOverAggregates(values(cv::Rect(0, 0, 10, 10)).clone(), 2), InputError);
  cv::Mat doubles;
  values.convertTo(doubles, CV_64F);
  EXPECT_THROW(h.meanOverAggregates(doubles, 2), InputError);
}

}  // namespace
}  // namespace facade
