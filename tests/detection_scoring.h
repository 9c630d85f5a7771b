#pragma once
// Scoring a FacadeSegmentation against a synthetic scene's truth: shared by test_facade_detection and
// bench/detection_accuracy so that the test asserts what docs/facade_labeling.md reports.

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include <opencv2/core.hpp>
#include "facade/evaluation.h"
#include "facade/facade_segmenter.h"
#include "facade/synthetic_scene.h"

namespace facade::test {

/// P(building) > 0.5 as a mask: what the MRF's mask is compared against.
inline cv::Mat thresholdProbability(const cv::Mat& probability)
{
  return probability > 0.5f;
}

/// How one true facade came out.
struct FacadeScore
{
  int id = 0;
  double frame_share = 0.0;         ///< its pixels / the frame's
  double observed_share = 0.0;      ///< its pixels with valid disparity / the frame's (the scoring rule, as in
                                    ///< test_gold_planes: a facade the matcher cannot see has no plane to find)
  double covered = 0.0;             ///< share of its pixels labelled with any plane
  int labels = 0;                   ///< facade labels holding >= 1 % of its pixels
  int largest = 0;                  ///< the facade label holding most of its pixels (0: none)
  double largest_share = 0.0;       ///< share of its pixels that label holds
  double largest_angle_deg = 90.0;  ///< metric angle between that label's plane and the exact plane
  bool detected = false;            ///< covered >= 5 % (issue 3's rule)
};

inline std::vector<FacadeScore> scoreFacades(const FacadeSegmentation& result, const SyntheticScene& scene)
{
  std::vector<FacadeScore> scores;
  const double frame = static_cast<double>(scene.facade_ids.total());
  for (const SyntheticFacade& truth : scene.facades) {
    FacadeScore score;
    score.id = truth.id;
    std::map<int, int> by_label;
    int pixels = 0, observed = 0;
    for (int v = 0; v < scene.facade_ids.rows; ++v)
      for (int u = 0; u < scene.facade_ids.cols; ++u)
        if (scene.facade_ids.at<std::uint16_t>(v, u) == truth.id) {
          ++pixels;
          observed += scene.disparity.at<float>(v, u) > 0.0f;
          if (const int l = result.facades.at<std::uint16_t>(v, u); l > 0)
            ++by_label[l];
        }
    score.frame_share = pixels / frame;
    score.observed_share = observed / frame;
    int covered = 0, most = 0;
    for (const auto& [label, count] : by_label) {
      covered += count;
      score.labels += count >= 0.01 * pixels ? 1 : 0;
      if (count > most)
        most = count, score.largest = label;
    }
    score.covered = pixels > 0 ? static_cast<double>(covered) / pixels : 0.0;
    score.largest_share = pixels > 0 ? static_cast<double>(most) / pixels : 0.0;
    if (score.largest > 0) {
      const auto& plane = result.planes[static_cast<std::size_t>(score.largest - 1)].plane;
      score.largest_angle_deg = dihedralAngleDeg(plane.metric(scene.calibration).normal, truth.metric.normal);
    }
    score.detected = score.covered >= 0.05;
    scores.push_back(score);
  }
  return scores;
}

/// Clutter (trees, cars, people) that stands in front of a facade: clutter pixels whose nearest facade behind
/// them, along the image column, is a true facade — and the share of them given a plane label.
struct ClutterScore
{
  long in_front = 0, labelled = 0;
  long mask_building = 0;  ///< of those, the pixels the building mask calls building
};

inline ClutterScore scoreClutter(const FacadeSegmentation& result, const SyntheticScene& scene)
{
  ClutterScore score;
  for (int u = 0; u < scene.clutter.cols; ++u) {
    // A clutter pixel is "in front of a facade" when a facade shows above it in the same image column.
    bool facade_above = false;
    for (int v = 0; v < scene.clutter.rows; ++v) {
      if (scene.facade_ids.at<std::uint16_t>(v, u) > 0)
        facade_above = true;
      if (scene.clutter.at<std::uint8_t>(v, u) != 0 && facade_above) {
        ++score.in_front;
        score.labelled += result.facades.at<std::uint16_t>(v, u) > 0 ? 1 : 0;
        score.mask_building += result.building.at<std::uint8_t>(v, u) != 0 ? 1 : 0;
      }
    }
  }
  return score;
}

}  // namespace facade::test
