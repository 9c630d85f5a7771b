// The stump trainer behind BmaClassifier::Trainer::Stumps (src/real_adaboost.h, private to the library).
#include "real_adaboost.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"

namespace facade::detail {
namespace {

TEST(RealAdaBoost, FindsTheSeparatingThresholdAndTheLeafValues)
{
  // Feature 1 separates the classes at 0.5; feature 0 is noise. One stump: the threshold between the classes, leaf
  // values ½ ln((W+ + ε) / (W- + ε)) with ε = 1 / (2N): pure leaves of weight ½ give ±½ ln((½ + ε) / ε).
  const int n = 200;
  cv::Mat x(n, 2, CV_32FC1), y(n, 1, CV_32SC1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    const bool positive = i % 2 == 0;
    x.at<float>(i, 0) = noise(rng);
    x.at<float>(i, 1) = positive ? 0.6f + 0.3f * noise(rng) : 0.1f + 0.3f * noise(rng);
    y.at<int>(i) = positive ? 1 : 0;
  }
  const std::vector<Stump> stumps = trainRealAdaBoost(x, y, {1, 64});
  ASSERT_EQ(stumps.size(), 1u);
  EXPECT_EQ(stumps[0].column, 1);
  EXPECT_GT(stumps[0].threshold, 0.4f);
  EXPECT_LT(stumps[0].threshold, 0.6f);
  const double epsilon = 0.5 / n;
  EXPECT_NEAR(stumps[0].left, -0.5 * std::log((0.5 + epsilon) / epsilon), 1e-9);
  EXPECT_NEAR(stumps[0].right, 0.5 * std::log((0.5 + epsilon) / epsilon), 1e-9);
  for (int i = 0; i < n; ++i)
    EXPECT_EQ(stumpSum(stumps, x.ptr<float>(i)) > 0.0, y.at<int>(i) == 1);
}

TEST(RealAdaBoost, LaterRoundsFixWhatTheFirstGotWrong)
{
  // XOR-free but not separable by one stump: positive when both features exceed 0.5. A sum of stumps learns the
  // corner (the training error drops with the rounds) and the same data give the same stumps.
  const int n = 400;
  cv::Mat x(n, 2, CV_32FC1), y(n, 1, CV_32SC1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int i = 0; i < n; ++i) {
    x.at<float>(i, 0) = u(rng);
    x.at<float>(i, 1) = u(rng);
    y.at<int>(i) = x.at<float>(i, 0) > 0.5f && x.at<float>(i, 1) > 0.5f ? 1 : 0;
  }
  const auto errors = [&](const std::vector<Stump>& stumps) {
    int wrong = 0;
    for (int i = 0; i < n; ++i)
      wrong += (stumpSum(stumps, x.ptr<float>(i)) > 0.0) != (y.at<int>(i) == 1);
    return wrong;
  };
  const std::vector<Stump> one = trainRealAdaBoost(x, y, {1, 64});
  const std::vector<Stump> many = trainRealAdaBoost(x, y, {30, 64});
  EXPECT_GT(errors(one), n / 10);
  EXPECT_LT(errors(many), n / 50);
  const std::vector<Stump> again = trainRealAdaBoost(x, y, {30, 64});
  ASSERT_EQ(again.size(), many.size());
  for (std::size_t k = 0; k < many.size(); ++k) {
    EXPECT_EQ(again[k].column, many[k].column);
    EXPECT_EQ(again[k].threshold, many[k].threshold);
    EXPECT_EQ(again[k].left, many[k].left);
  }
}

TEST(RealAdaBoost, ConstantFeaturesGiveAConstantStumpAndBadInputThrows)
{
  cv::Mat x(10, 1, CV_32FC1, cv::Scalar(2.0f)), y(10, 1, CV_32SC1, cv::Scalar(0));
  y.rowRange(0, 3).setTo(1);
  const std::vector<Stump> stumps = trainRealAdaBoost(x, y, {2, 16});
  ASSERT_EQ(stumps.size(), 2u);
  EXPECT_EQ(stumps[0].column, -1);  // nothing to split on: the prior, ½ ln(0.3 / 0.7) up to ε
  EXPECT_NEAR(stumps[0].left, 0.5 * std::log((0.3 + 0.05) / (0.7 + 0.05)), 1e-9);
  EXPECT_THROW(trainRealAdaBoost(cv::Mat(), y), InputError);
  EXPECT_THROW(trainRealAdaBoost(x, cv::Mat(9, 1, CV_32SC1, cv::Scalar(0))), InputError);
  EXPECT_THROW(trainRealAdaBoost(x, cv::Mat(10, 1, CV_32SC1, cv::Scalar(2))), InputError);
  EXPECT_THROW(trainRealAdaBoost(x, y, {0, 16}), InputError);
  EXPECT_THROW(trainRealAdaBoost(x, y, {1, 300}), InputError);
}

}  // namespace
}  // namespace facade::detail
