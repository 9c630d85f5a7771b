#pragma once
/// \file facade_sequence.h
/// \brief A robot's loop: frames fed one after another to one object that keeps its buffers and gives each facade
/// an id that stays the same while the facade stays in view.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include <opencv2/core/mat.hpp>

#include "facade/bma_classifier.h"
#include "facade/calibration.h"
#include "facade/facade_segmenter.h"
#include "facade/facade_tracker.h"

namespace facade {

/// \brief FacadeSegmenter and FacadeTracker together, frame after frame.
///
/// Each frame is segmented exactly as a FacadeSegmenter with the same options segments it alone (the buffers kept
/// from frame to frame change no result); the tracker then names its facades.
///
/// \code
/// facade::FacadeSequence sequence(facade::FacadeSegmenter::Options::defaults(16.0));
/// while (camera.grab(image, disparity_px)) {
///   const facade::FacadeSequence::Frame frame = sequence.process(image, disparity_px, classifier, calibration);
///   for (std::size_t k = 0; k < frame.segmentation.planes.size(); ++k)
///     std::cout << "facade " << frame.facade_ids[k] << ": " << frame.segmentation.planes[k].plane.c() << "\n";
/// }
/// \endcode
class FacadeSequence
{
public:
  struct Frame
  {
    FacadeSegmentation segmentation;  ///< as FacadeSegmenter::segment() gives it; timing_ms gains "track"
    std::vector<int> facade_ids;      ///< the track id of each of segmentation.planes
    std::size_t index = 0;            ///< 0 for the first frame since construction or reset()
  };

  /// The tracker compares planes with the segmenter's depth_scale when there is no calibration.
  explicit FacadeSequence(const FacadeSegmenter::Options& segmenter, FacadeTracker::Options tracker = {});

  /// \brief The next frame from its disparity and P(building) (FacadeSegmenter::segment's arguments).
  Frame process(const cv::Mat& disparity_px, const cv::Mat& probability,
                const std::optional<StereoCalibration>& calibration = std::nullopt,
                const std::optional<Eigen::Vector3d>& up = std::nullopt);
  /// \brief The next frame from the left image, its disparity and the classifier.
  Frame process(const cv::Mat& image, const cv::Mat& disparity_px, const BmaClassifier& classifier,
                const std::optional<StereoCalibration>& calibration = std::nullopt,
                const std::optional<Eigen::Vector3d>& up = std::nullopt);

  /// \brief A new sequence: the tracks end (their ids are not given again); the buffers stay.
  void reset();

private:
  Frame track(FacadeSegmentation segmentation, const std::optional<StereoCalibration>& calibration);

  FacadeSegmenter segmenter_;
  FacadeTracker tracker_;
  std::size_t frames_ = 0;
};

}  // namespace facade
