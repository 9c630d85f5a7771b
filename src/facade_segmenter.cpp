#include "facade/facade_segmenter.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "facade/errors.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::Clock;
using detail::msSince;

}  // namespace

void FacadeSegmenter::Options::validate() const
{
  candidates.validate();
  labeler.validate();
}

FacadeSegmenter::Options FacadeSegmenter::Options::paper(double disparity_scale)
{
  Options options;
  options.candidates = PlaneCandidateExtractor::Options::paper(disparity_scale);
  options.labeler = FacadeLabeler::Options::paper();
  return options;
}

FacadeSegmenter::Options FacadeSegmenter::Options::defaults(double disparity_scale)
{
  Options options;
  options.candidates = PlaneCandidateExtractor::Options::defaults(disparity_scale);
  options.labeler = FacadeLabeler::Options::defaults();
  return options;
}

FacadeSegmenter::Options FacadeSegmenter::Options::preset(const std::string& name, double disparity_scale)
{
  if (name == "paper")
    return paper(disparity_scale);
  if (name == "default")
    return defaults(disparity_scale);
  throw InputError("unknown preset '" + name + "' (expected paper or default)");
}

FacadeSegmentation FacadeSegmenter::segment(const cv::Mat& disparity_px, const cv::Mat& probability,
                                            const std::optional<StereoCalibration>& calibration) const
{
  options_.validate();
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError(
        "FacadeSegmenter: the disparity map must be a non-empty 1-channel CV_32F image (pixels, NaN invalid)");
  if (probability.type() != CV_32FC1 || probability.size() != disparity_px.size())
    throw InputError("FacadeSegmenter: the probability map must be CV_32FC1 of the disparity map's size " +
                     std::to_string(disparity_px.cols) + "x" + std::to_string(disparity_px.rows));
  if (calibration)
    calibration->validate();

  const auto start = Clock::now();
  FacadeSegmentation result;
  const FacadeLabeler& labeler = labeler_;
  // The mid level first: it needs nothing from the planes, and a bad probability map fails before any work.
  const BuildingLabels building = labeler.labelBuilding(probability);
  result.building = building.mask;
  result.mid_energy = building.energy;

  auto stage = Clock::now();
  result.candidates = candidates_.extract(disparity_px, calibration);
  const double candidates_ms = msSince(stage);
  std::vector<Plane> candidate_planes;
  for (const auto& candidate : result.candidates.planes)
    candidate_planes.push_back(candidate.plane);

  const FacadeLabels labels = labeler.labelFacades(disparity_px, result.building, candidate_planes);
  result.high_energy = labels.energy;

  // Facades: the labels in use, numbered 1..n in candidate order.
  stage = Clock::now();
  const int width = disparity_px.cols;
  std::vector<int> facade_of(candidate_planes.size() + 1, 0);
  for (std::size_t k = 0; k < labels.pixels.size(); ++k) {
    if (labels.pixels[k] == 0 || static_cast<std::size_t>(labels.pixels[k]) < options_.min_facade_px)
      continue;
    SegmentedFacade facade;
    facade.id = static_cast<int>(result.planes.size()) + 1;
    facade.candidate_id = result.candidates.planes[k].id;
    facade.plane = labels.planes[k];
    facade.indices.indices.reserve(static_cast<std::size_t>(labels.pixels[k]));
    facade_of[k + 1] = facade.id;
    result.planes.push_back(std::move(facade));
  }
  result.facades = cv::Mat(disparity_px.size(), CV_16UC1, cv::Scalar(0));
  std::vector<PlaneFit> fits(result.planes.size());
  for (int v = 0; v < disparity_px.rows; ++v)
    for (int u = 0; u < width; ++u) {
      const int id = facade_of[labels.labels.at<std::uint16_t>(v, u)];
      if (id == 0)
        continue;
      result.facades.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(id);
      SegmentedFacade& facade = result.planes[static_cast<std::size_t>(id - 1)];
      facade.indices.indices.push_back(v * width + u);
      const float d = disparity_px.at<float>(v, u);
      if (isValidDisparity(d) && facade.plane.residualPx(u, v, d) < options_.labeler.refit_inlier_px) {
        fits[static_cast<std::size_t>(id - 1)].add(u, v, d);
        ++facade.inliers;
      }
    }
  const double depth_scale = options_.candidates.depth_scale;
  for (std::size_t i = 0; i < result.planes.size(); ++i) {
    SegmentedFacade& facade = result.planes[i];
    Plane fitted;
    facade.covariance = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
    facade.residual_rms_px = std::numeric_limits<double>::quiet_NaN();
    if (fits[i].solve(fitted, facade.covariance, facade.residual_rms_px))
      facade.covariance *= bandLimitedCovarianceFactor(facade.residual_rms_px, options_.labeler.refit_inlier_px);
    facade.normal_uvd = facade.plane.uvdNormal(depth_scale);
    facade.coefficients = facade.plane.toModelCoefficients(depth_scale);
    if (calibration)
      facade.metric = facade.plane.metric(*calibration);
  }
  result.probability = probability;
  result.timing_ms = {{"candidates", candidates_ms},
                      {"mid_level", building.ms},
                      {"high_level", labels.ms},
                      {"facades", msSince(stage)},
                      {"total", msSince(start)}};
  return result;
}

FacadeSegmentation FacadeSegmenter::segment(const cv::Mat& image, const cv::Mat& disparity_px,
                                            const BmaClassifier& classifier,
                                            const std::optional<StereoCalibration>& calibration) const
{
  const auto start = Clock::now();
  const cv::Mat probability = classifier.predict(image, disparity_px);
  const double classify_ms = msSince(start);
  FacadeSegmentation result = segment(disparity_px, probability, calibration);
  result.timing_ms.insert(result.timing_ms.begin(), {"classify", classify_ms});
  result.timing_ms.back().second = msSince(start);
  return result;
}

}  // namespace facade
