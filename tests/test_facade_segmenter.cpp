#include <algorithm>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/facade_segmenter.h"
#include "facade/synthetic_scene.h"

namespace {

using facade::FacadeSegmenter;

const facade::SyntheticScene& scene()
{
  static const facade::SyntheticScene s = [] {
    facade::SyntheticSceneGenerator::Options o;
    o.seed = 24;  // the sample frame in data/
    return facade::SyntheticSceneGenerator(o).generate();
  }();
  return s;
}

TEST(FacadeSegmenter, ResultIsConsistent)
{
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  for (const auto* preset : {"paper", "default"}) {
    const auto result =
        FacadeSegmenter(FacadeSegmenter::Options::preset(preset, 16.0)).segment(scene().disparity, probability, scene().calibration);
    ASSERT_EQ(result.building.size(), scene().disparity.size());
    ASSERT_EQ(result.facades.type(), CV_16UC1);
    ASSERT_FALSE(result.planes.empty()) << preset;
    std::size_t labelled = 0;
    for (std::size_t i = 0; i < result.planes.size(); ++i) {
      const auto& f = result.planes[i];
      EXPECT_EQ(f.id, static_cast<int>(i) + 1);
      EXPECT_FALSE(f.indices.indices.empty());
      EXPECT_TRUE(std::is_sorted(f.indices.indices.begin(), f.indices.indices.end()));
      for (const auto index : f.indices.indices)
        ASSERT_EQ(result.facades.ptr<std::uint16_t>()[index], f.id);
      labelled += f.indices.indices.size();
      ASSERT_TRUE(f.metric.has_value());
      EXPECT_NEAR(f.normal_uvd.norm(), 1.0, 1e-9);
      ASSERT_EQ(f.coefficients.values.size(), 4u);
      EXPECT_LE(f.inliers, f.indices.indices.size());
      EXPECT_GE(f.candidate_id, 1);
    }
    EXPECT_EQ(labelled, static_cast<std::size_t>(cv::countNonZero(result.facades)));
    ASSERT_FALSE(result.timing_ms.empty());
    EXPECT_EQ(result.timing_ms.back().first, "total");
  }
}

TEST(FacadeSegmenter, DefaultKeepsPlanesOnTheBuilding)
{
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  const auto result = FacadeSegmenter(FacadeSegmenter::Options::defaults(16.0))
                          .segment(scene().disparity, probability, scene().calibration);
  EXPECT_EQ(cv::countNonZero((result.facades > 0) & (result.building == 0)), 0);
}

TEST(FacadeSegmenter, DegenerateFramesGiveNoFacades)
{
  const FacadeSegmenter segmenter(FacadeSegmenter::Options::defaults(16.0));
  const cv::Mat background(scene().disparity.size(), CV_32FC1, cv::Scalar(0.0));
  const auto none = segmenter.segment(scene().disparity, background, scene().calibration);
  EXPECT_EQ(cv::countNonZero(none.building), 0);
  EXPECT_TRUE(none.planes.empty());
  EXPECT_EQ(cv::countNonZero(none.facades), 0);
  const cv::Mat invalid(scene().disparity.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const auto blind = segmenter.segment(invalid, facade::noisyBuildingProbability(scene().building), scene().calibration);
  EXPECT_TRUE(blind.candidates.planes.empty());
  EXPECT_TRUE(blind.planes.empty());
}

TEST(FacadeSegmenter, RejectsMismatchedInputs)
{
  const FacadeSegmenter segmenter(FacadeSegmenter::Options::defaults(16.0));
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  EXPECT_THROW(segmenter.segment(scene().disparity, probability(cv::Rect(0, 0, 100, 100)).clone()), facade::InputError);
  cv::Mat as_bytes;
  probability.convertTo(as_bytes, CV_8U, 255.0);
  EXPECT_THROW(segmenter.segment(scene().disparity, as_bytes), facade::InputError);
  EXPECT_THROW(segmenter.segment(cv::Mat(), probability), facade::InputError);
  EXPECT_THROW(FacadeSegmenter::Options::preset("fast", 16.0), facade::InputError);
}

TEST(NoisyBuildingProbability, IsSeededAndSidesWithTheTruth)
{
  facade::ProbabilityNoise noise;
  noise.seed = 3;
  const cv::Mat a = facade::noisyBuildingProbability(scene().building, noise);
  const cv::Mat b = facade::noisyBuildingProbability(scene().building, noise);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::mean(a, scene().building)[0], 0.6);
  EXPECT_LT(cv::mean(a, scene().building == 0)[0], 0.4);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(a, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
}

}  // namespace
