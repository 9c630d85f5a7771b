// The stacked columns of a BMA+D image + disparity model (src/bma_stacked_columns.h, private to the library).
#include "bma_stacked_columns.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/aggregation.h"
#include "facade/errors.h"

namespace facade {
namespace {

// Four flat gray quadrants (the hierarchy keeps them apart) and a random F map.
struct Frame
{
  cv::Mat gray, f;
  AggregateHierarchy hierarchy, disparity;
};

Frame quadrants(int width, int height)
{
  Frame frame;
  frame.gray.create(height, width, CV_8UC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      frame.gray.at<std::uint8_t>(y, x) =
          static_cast<std::uint8_t>((x < width / 2 ? 40 : 120) + (y < height / 2 ? 0 : 80));
  frame.f.create(height, width, CV_32FC1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  for (int p = 0; p < width * height; ++p)
    frame.f.ptr<float>()[p] = value(rng);
  frame.hierarchy = MultilevelAggregation(MultilevelAggregation::Options::intensity()).compute(frame.gray);
  // A disparity of two halves, left and right: another partition than the gray quadrants.
  cv::Mat disparity(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      disparity.at<float>(y, x) = x < width / 3 ? 20.0f : 8.0f;
  frame.disparity = MultilevelAggregation(MultilevelAggregation::Options::disparity())
                        .compute(MultilevelAggregation::disparityStatistic(disparity));
  return frame;
}

double naiveMean(const cv::Mat& f, int x0, int y0, int x1, int y1)
{
  double sum = 0.0;
  int count = 0;
  for (int y = std::max(y0, 0); y < std::min(y1, f.rows); ++y)
    for (int x = std::max(x0, 0); x < std::min(x1, f.cols); ++x) {
      sum += f.at<float>(y, x);
      ++count;
    }
  return count ? sum / count : 0.0;
}

TEST(StackedColumns, WithoutContextTheScoreAlone)
{
  const Frame frame = quadrants(40, 30);
  const std::vector<cv::Mat> maps = detail::stackedColumns(frame.f, frame.hierarchy, frame.disparity, false);
  ASSERT_EQ(maps.size(), 1u);
  EXPECT_EQ(maps[0].data, frame.f.data);
  EXPECT_EQ(detail::stackedColumnNames(false), std::vector<std::string>{"image_model.score"});
}

TEST(StackedColumns, ContextIsTheMeanScoreOverAggregatesAndAdjacentSquares)
{
  const Frame frame = quadrants(90, 70);
  const std::vector<std::string>& names = detail::stackedColumnNames(true);
  const std::vector<cv::Mat> maps = detail::stackedColumns(frame.f, frame.hierarchy, frame.disparity, true);
  ASSERT_EQ(maps.size(), names.size());
  ASSERT_EQ(names.size(), 19u);
  EXPECT_EQ(names[0], "image_model.score");
  EXPECT_EQ(cv::norm(maps[0], frame.f, cv::NORM_INF), 0.0);
  // Levels 2, 4, 6 of the intensity hierarchy, then of the disparity hierarchy: the mean F over each pixel's
  // aggregate.
  for (int k = 0; k < 6; ++k) {
    const int level = 2 + 2 * (k % 3);
    const AggregateHierarchy& h = k < 3 ? frame.hierarchy : frame.disparity;
    const std::size_t c = static_cast<std::size_t>(1 + k);
    ASSERT_EQ(names[c], std::string("image_model.context.") + (k < 3 ? "level" : "disp_level") + std::to_string(level));
    const AggregateLevel& l = h.levels[static_cast<std::size_t>(level - 1)];
    std::vector<double> sum(static_cast<std::size_t>(l.size()), 0.0);
    for (int p = 0; p < frame.f.rows * frame.f.cols; ++p)
      sum[static_cast<std::size_t>(l.node_of_pixel.ptr<int>()[p])] += frame.f.ptr<float>()[p];
    for (int p = 0; p < frame.f.rows * frame.f.cols; ++p) {
      const int a = l.node_of_pixel.ptr<int>()[p];
      ASSERT_NEAR(maps[c].ptr<float>()[p], sum[static_cast<std::size_t>(a)] / l.mass[a], 1e-5)
          << names[c] << " at pixel " << p;
    }
  }
  // The two hierarchies differ: their context columns do too.
  EXPECT_GT(cv::norm(maps[3], maps[6], cv::NORM_INF), 0.1);
  // The squares: checked against a naive mean at every pixel, borders included.
  const int sides[] = {8, 24, 64};
  for (int direction = 0; direction < 4; ++direction)
    for (int s = 0; s < 3; ++s) {
      const int side = sides[s], half = side / 2;
      const std::size_t c = static_cast<std::size_t>(7 + direction * 3 + s);
      SCOPED_TRACE(names[c]);
      for (int y = 0; y < frame.f.rows; ++y)
        for (int x = 0; x < frame.f.cols; ++x) {
          const double expected = direction == 0   ? naiveMean(frame.f, x - half, y - side, x - half + side, y)
                                  : direction == 1 ? naiveMean(frame.f, x - half, y + 1, x - half + side, y + 1 + side)
                                  : direction == 2 ? naiveMean(frame.f, x - side, y - half, x, y - half + side)
                                                   : naiveMean(frame.f, x + 1, y - half, x + 1 + side, y - half + side);
          ASSERT_NEAR(maps[c].at<float>(y, x), expected, 1e-5) << "at " << x << "," << y;
        }
    }
  EXPECT_EQ(names[7], "image_model.context.above8");
  EXPECT_EQ(names[18], "image_model.context.right64");
  // Nothing above the first row, nothing to the right of the last column.
  EXPECT_EQ(maps[7].at<float>(0, 10), 0.0f);
  EXPECT_EQ(maps[18].at<float>(10, frame.f.cols - 1), 0.0f);
}

TEST(StackedColumns, RefusesAnotherTypeOrSize)
{
  const Frame frame = quadrants(40, 30);
  cv::Mat wrong;
  frame.f.convertTo(wrong, CV_64F);
  EXPECT_THROW(detail::stackedColumns(wrong, frame.hierarchy, frame.disparity, true), InputError);
  EXPECT_THROW(detail::stackedColumns(frame.f(cv::Rect(0, 0, 20, 30)).clone(), frame.hierarchy, frame.disparity, true),
               InputError);
  const Frame other = quadrants(30, 30);
  EXPECT_THROW(detail::stackedColumns(frame.f, frame.hierarchy, other.disparity, true), InputError);
}

}  // namespace
}  // namespace facade
