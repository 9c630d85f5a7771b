// FacadeTracker on hand-made label maps (ids by overlap and plane, one to one, tracks that end), and FacadeSequence
// on a synthetic scene (each frame as the segmenter alone gives it, ids that stay).

#include <algorithm>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/facade_segmenter.h"
#include "facade/facade_sequence.h"
#include "facade/facade_tracker.h"
#include "facade/synthetic_scene.h"

namespace {

using facade::FacadeTracker;
using facade::Plane;

// A frame of \p rects: label k + 1 inside rects[k] (later rectangles over earlier ones).
cv::Mat labels(const std::vector<cv::Rect>& rects, cv::Size size = {120, 80})
{
  cv::Mat out(size, CV_16UC1, cv::Scalar(0));
  for (std::size_t k = 0; k < rects.size(); ++k)
    out(rects[k] & cv::Rect(0, 0, size.width, size.height)).setTo(static_cast<int>(k) + 1);
  return out;
}

const Plane kWallA(0.02, 0.0, 10.0);   // a wall turned to the left
const Plane kWallB(-0.02, 0.0, 14.0);  // one turned to the right

TEST(FacadeTracker, TheSameFacadesKeepTheirIdsAsTheyMove)
{
  FacadeTracker tracker;
  EXPECT_EQ(tracker.update(labels({{0, 0, 50, 60}, {60, 0, 50, 60}}), {kWallA, kWallB}), (std::vector<int>{1, 2}));
  EXPECT_EQ(tracker.trackCount(), 2u);
  // A few pixels to the right, listed the other way round: the ids follow the facades, not the labels.
  EXPECT_EQ(tracker.update(labels({{64, 0, 50, 60}, {4, 0, 50, 60}}), {kWallB, kWallA}), (std::vector<int>{2, 1}));
  // One facade going out of view (a sliver left) still overlaps its track within the smaller region.
  EXPECT_EQ(tracker.update(labels({{100, 0, 20, 60}, {8, 0, 50, 60}}), {kWallB, kWallA}), (std::vector<int>{2, 1}));
}

TEST(FacadeTracker, AnotherPlaneOnTheSamePixelsIsANewFacade)
{
  FacadeTracker tracker;
  ASSERT_EQ(tracker.update(labels({{0, 0, 60, 60}}), {kWallA}), (std::vector<int>{1}));
  // Turned by far more than max_angle_deg (the uvd normals without a calibration).
  EXPECT_EQ(tracker.update(labels({{0, 0, 60, 60}}), {kWallB}), (std::vector<int>{2}));
  // The same orientation 5 px of disparity nearer: a wall in front, not the same one.
  EXPECT_EQ(tracker.update(labels({{0, 0, 60, 60}}), {Plane(-0.02, 0.0, 19.0)}), (std::vector<int>{3}));
  // Within the bounds: the same facade, its plane refined.
  EXPECT_EQ(tracker.update(labels({{0, 0, 60, 60}}), {Plane(-0.0201, 0.0, 19.3)}), (std::vector<int>{3}));
}

TEST(FacadeTracker, MatchesAreOneToOneBestOverlapFirst)
{
  FacadeTracker tracker;
  ASSERT_EQ(tracker.update(labels({{0, 0, 100, 60}}), {kWallA}), (std::vector<int>{1}));
  // The wall splits in two pieces of one plane: the larger share keeps the id, the other is new.
  EXPECT_EQ(tracker.update(labels({{0, 0, 30, 60}, {30, 0, 70, 60}}), {kWallA, kWallA}), (std::vector<int>{2, 1}));
}

TEST(FacadeTracker, ATrackMissedTooLongEndsAndItsIdIsNeverReused)
{
  FacadeTracker::Options options;
  options.max_missed_frames = 1;
  FacadeTracker tracker(options);
  const cv::Mat wall = labels({{0, 0, 60, 60}});
  ASSERT_EQ(tracker.update(wall, {kWallA}), (std::vector<int>{1}));
  // Hidden for one frame (nothing labelled): it comes back with its id.
  EXPECT_TRUE(tracker.update(labels({}), {}).empty());
  EXPECT_EQ(tracker.update(wall, {kWallA}), (std::vector<int>{1}));
  // Hidden for two: it ended; back, it is a new facade.
  tracker.update(labels({}), {});
  tracker.update(labels({}), {});
  EXPECT_EQ(tracker.trackCount(), 0u);
  EXPECT_EQ(tracker.update(wall, {kWallA}), (std::vector<int>{2}));
  tracker.reset();
  EXPECT_EQ(tracker.trackCount(), 0u);
  EXPECT_EQ(tracker.update(wall, {kWallA}), (std::vector<int>{3}));
}

TEST(FacadeTracker, BadInputIsAnInputError)
{
  FacadeTracker tracker;
  EXPECT_THROW(tracker.update(cv::Mat(), {}), facade::InputError);
  EXPECT_THROW(tracker.update(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)), {}), facade::InputError);
  EXPECT_THROW(tracker.update(labels({{0, 0, 10, 10}}), {}), facade::InputError);  // label 1, no plane
  ASSERT_NO_THROW(tracker.update(labels({{0, 0, 10, 10}}), {kWallA}));
  EXPECT_THROW(tracker.update(labels({{0, 0, 10, 10}}, {60, 40}), {kWallA}), facade::InputError);
  FacadeTracker::Options options;
  options.min_overlap = 0.0;
  EXPECT_THROW(FacadeTracker{options}, facade::InputError);
  options = {};
  options.max_missed_frames = -1;
  EXPECT_THROW(FacadeTracker{options}, facade::InputError);
}

TEST(FacadeSequence, EachFrameAsTheSegmenterAloneAndIdsThatStay)
{
  facade::SyntheticSceneGenerator::Options scene_options;
  scene_options.seed = 24;  // the sample frame in data/
  const facade::SyntheticScene scene = facade::SyntheticSceneGenerator(scene_options).generate();
  scene_options.seed = 7;
  const facade::SyntheticScene other = facade::SyntheticSceneGenerator(scene_options).generate();
  const auto options = facade::FacadeSegmenter::Options::defaults(16.0);
  const cv::Mat probability = facade::noisyBuildingProbability(scene.building);
  const cv::Mat other_probability = facade::noisyBuildingProbability(other.building);

  facade::FacadeSequence sequence(options);
  const auto first = sequence.process(scene.disparity, probability, scene.calibration);
  const auto alone = facade::FacadeSegmenter(options).segment(scene.disparity, probability, scene.calibration);
  ASSERT_FALSE(alone.planes.empty());
  EXPECT_EQ(cv::countNonZero(first.segmentation.facades != alone.facades), 0);
  ASSERT_EQ(first.segmentation.planes.size(), alone.planes.size());
  for (std::size_t k = 0; k < alone.planes.size(); ++k)
    EXPECT_EQ(first.segmentation.planes[k].plane.coefficients(), alone.planes[k].plane.coefficients());
  EXPECT_EQ(first.index, 0u);
  std::vector<int> ids(alone.planes.size());
  for (std::size_t k = 0; k < ids.size(); ++k)
    ids[k] = static_cast<int>(k) + 1;
  EXPECT_EQ(first.facade_ids, ids);
  EXPECT_EQ(first.segmentation.timing_ms.back().first, "total");
  EXPECT_NE(std::find_if(first.segmentation.timing_ms.begin(), first.segmentation.timing_ms.end(),
                         [](const auto& stage) { return stage.first == "track"; }),
            first.segmentation.timing_ms.end());

  // Another scene between two views of the first: its buffers change nothing, and the first scene's facades that
  // the other one did not cover come back with their ids (a track lasts max_missed_frames); every other id is new.
  const auto between = sequence.process(other.disparity, other_probability, other.calibration);
  const auto again = sequence.process(scene.disparity, probability, scene.calibration);
  EXPECT_EQ(again.index, 2u);
  EXPECT_EQ(cv::countNonZero(again.segmentation.facades != alone.facades), 0);
  int largest = static_cast<int>(ids.size());
  for (const int id : between.facade_ids)
    largest = std::max(largest, id);
  int returned = 0;
  for (const int id : again.facade_ids) {
    EXPECT_TRUE(id <= static_cast<int>(ids.size()) || id > largest) << id;
    returned += id <= static_cast<int>(ids.size());
  }
  EXPECT_GE(returned, 1);
  sequence.reset();
  const auto restarted = sequence.process(scene.disparity, probability, scene.calibration);
  EXPECT_EQ(restarted.index, 0u);
  for (const int id : restarted.facade_ids)
    EXPECT_GT(id, again.facade_ids.empty() ? 0 : *std::max_element(again.facade_ids.begin(), again.facade_ids.end()));
}

}  // namespace
