#pragma once
/// \file facade_tracker.h
/// \brief Facade ids that stay the same from frame to frame while a facade stays in view.

#include <cstddef>
#include <optional>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "facade/calibration.h"
#include "facade/plane.h"

namespace facade {

/// \brief Tracks facades through a sequence by overlap and plane: a facade of the new frame takes the id of the
/// track whose last seen pixels it shares most of, when the overlap is large enough and their planes agree;
/// otherwise it starts a new track.
///
/// The overlap is measured in the image, without motion compensation: at a robot's frame rate a facade moves a few
/// pixels between frames. A track's pixels are those it held when last seen; a track unseen for more than
/// max_missed_frames frames ends, and its id is never given again. Ids start at 1.
///
/// \code
/// facade::FacadeTracker tracker;
/// for (...) {
///   const facade::FacadeSegmentation result = segmenter.segment(disparity_px, probability, calibration);
///   const std::vector<int> ids = tracker.update(result.facades, planesOf(result), calibration);
///   // ids[k]: the track of result.planes[k]
/// }
/// \endcode
class FacadeTracker
{
public:
  struct Options
  {
    /// Overlap needed to continue a track: shared pixels over the smaller of the two regions (a facade coming into
    /// view grows; one going out shrinks).
    double min_overlap = 0.5;
    /// Largest angle between the two planes' normals (metric with a calibration, else (u, v, -depth_scale·D)).
    double max_angle_deg = 15.0;
    /// Largest mean disparity difference between the two planes over the shared pixels, in pixels of disparity.
    double max_disparity_px = 2.0;
    /// depth_scale of the (u, v, -depth_scale·D) normals compared without a calibration.
    double depth_scale = 100.0;
    /// Frames a track may go unseen and still continue.
    int max_missed_frames = 2;
    /// \brief Throws facade::InputError naming the first bad field.
    void validate() const;
  };

  FacadeTracker() = default;
  explicit FacadeTracker(const Options& options) : options_(options) { options_.validate(); }

  /// \brief The track id of each facade of a new frame: \p facades (CV_16UC1, 0 = none, k = planes[k - 1]) and their
  /// \p planes (disparity planes). Matches one to one among the pairs that qualify, most shared pixels first (a
  /// facade seen in two pieces continues its track in the larger). Throws facade::InputError when
  /// \p facades is not CV_16UC1, holds a label beyond planes.size(), or has another size than the previous frames
  /// (reset() starts again).
  std::vector<int> update(const cv::Mat& facades, const std::vector<Plane>& planes,
                          const std::optional<StereoCalibration>& calibration = std::nullopt);

  /// \brief Forgets every track (ids go on from where they were, never reused).
  void reset();

  /// \brief The tracks alive after the last update().
  std::size_t trackCount() const { return tracks_.size(); }

private:
  struct Track
  {
    int id = 0;
    Plane plane;
    int missed = 0;  ///< frames since it was last seen
  };
  Options options_;
  std::vector<Track> tracks_;
  cv::Mat last_seen_;  ///< CV_32SC1: per pixel, the index + 1 into tracks_ of the track last seen there (0: none)
  int next_id_ = 1;
};

}  // namespace facade
