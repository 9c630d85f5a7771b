#include "facade/facade_sequence.h"

#include <utility>

#include "stopwatch.h"

namespace facade {

namespace {

FacadeTracker::Options withDepthScale(FacadeTracker::Options options, double depth_scale)
{
  options.depth_scale = depth_scale;
  return options;
}

}  // namespace

FacadeSequence::FacadeSequence(const FacadeSegmenter::Options& segmenter, FacadeTracker::Options tracker)
    : segmenter_(segmenter), tracker_(withDepthScale(tracker, segmenter.candidates.depth_scale))
{
}

FacadeSequence::Frame FacadeSequence::process(const cv::Mat& disparity_px, const cv::Mat& probability,
                                              const std::optional<StereoCalibration>& calibration,
                                              const std::optional<Eigen::Vector3d>& up)
{
  return track(segmenter_.segment(disparity_px, probability, calibration, up), calibration);
}

FacadeSequence::Frame FacadeSequence::process(const cv::Mat& image, const cv::Mat& disparity_px,
                                              const BmaClassifier& classifier,
                                              const std::optional<StereoCalibration>& calibration,
                                              const std::optional<Eigen::Vector3d>& up)
{
  return track(segmenter_.segment(image, disparity_px, classifier, calibration, up), calibration);
}

void FacadeSequence::reset()
{
  tracker_.reset();
  frames_ = 0;
}

FacadeSequence::Frame FacadeSequence::track(FacadeSegmentation segmentation,
                                            const std::optional<StereoCalibration>& calibration)
{
  const auto start = detail::Clock::now();
  std::vector<Plane> planes;
  planes.reserve(segmentation.planes.size());
  for (const SegmentedFacade& facade : segmentation.planes)
    planes.push_back(facade.plane);
  Frame frame;
  frame.facade_ids = tracker_.update(segmentation.facades, planes, calibration);
  frame.index = frames_++;
  const double track_ms = detail::msSince(start);
  // "total" stays last: the segmentation's and the tracking's.
  segmentation.timing_ms.back().second += track_ms;
  segmentation.timing_ms.insert(segmentation.timing_ms.end() - 1, {"track", track_ms});
  frame.segmentation = std::move(segmentation);
  return frame;
}

}  // namespace facade
