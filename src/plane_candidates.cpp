#include "facade/plane_candidates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include <pcl/sample_consensus/ransac.h>
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "candidate_ransac.h"
#include "candidate_refit.h"
#include "candidate_set.h"
#include "candidate_support.h"
#include "facade/errors.h"
#include "facade/plane_fit.h"
#include "facade/sac_model_normal_weighted_plane.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::CandidateSet;
using detail::Clock;
using detail::Lattice;
using detail::makeLattice;
using detail::msSince;
using detail::PassBuffers;
using detail::RansacRound;
using detail::ransacRound;
using detail::Refitter;
using detail::unsupportedPixels;

// Refit passes but the last run on every kCoarseStride-th pixel in each direction: the planes converge just as well
// on a quarter of the pixels; the final support and covariance use them all.
constexpr int kCoarseStride = 2;

}  // namespace

std::string toString(CandidateStop stop)
{
  switch (stop) {
    case CandidateStop::Clustered:
      return "clustered";
    case CandidateStop::NoConsensus:
      return "no-consensus";
    case CandidateStop::MaxPlanes:
      return "max-planes";
    case CandidateStop::TooFewSamples:
      return "too-few-samples";
  }
  return "unknown";
}

void PlaneCandidateExtractor::Options::validate() const
{
  const auto fail = [](const std::string& what) { throw InputError("PlaneCandidateExtractor options: " + what); };
  if (sampling.sample_count < 3)
    fail("sampling.sample_count must be >= 3");
  if (sampling.window_px < 3 || sampling.window_px % 2 == 0)
    fail("sampling.window_px must be odd and >= 3");
  if (sampling.min_neighbours < 3)
    fail("sampling.min_neighbours must be >= 3");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    fail("depth_scale must be finite and > 0");
  if (!(ransac.normal_weight >= 0.0 && ransac.normal_weight <= 1.0))
    fail("ransac.normal_weight must be in [0, 1]");
  if (!(thresholdPx() > 0.0) || !std::isfinite(thresholdPx()))
    fail("sigma_px · threshold_sigmas must be finite and > 0");
  if (!(ransac.clustered_fraction > 0.0 && ransac.clustered_fraction <= 1.0))
    fail("ransac.clustered_fraction must be in (0, 1]");
  if (ransac.max_iterations < 1)
    fail("ransac.max_iterations must be >= 1");
  if (!(ransac.confidence > 0.0 && ransac.confidence < 1.0))
    fail("ransac.confidence must be in (0, 1)");
  if (ransac.min_inliers < 3)
    fail("ransac.min_inliers must be >= 3");
  if (sampling.rounds < 1)
    fail("sampling.rounds must be >= 1");
  if (ransac.max_planes < 1)
    fail("ransac.max_planes must be >= 1");
  if (refit.iterations < 1)
    fail("refit.iterations must be >= 1");
  if (!(sampling.min_unsupported_share >= 0.0 && sampling.min_unsupported_share <= 1.0))
    fail("sampling.min_unsupported_share must be in [0, 1]");
  if (!(refit.min_support_share >= 0.0 && refit.min_support_share <= 1.0))
    fail("refit.min_support_share must be in [0, 1]");
  if (!(split.resplit_max_tilt_deg >= 0.0 && split.resplit_max_tilt_deg <= 90.0))
    fail("split.resplit_max_tilt_deg must be in [0, 90]");
}

std::size_t PlaneCandidateExtractor::Options::minSupportPx(std::size_t frame_pixels) const
{
  return static_cast<std::size_t>(std::llround(refit.min_support_share * static_cast<double>(frame_pixels)));
}

std::size_t PlaneCandidateExtractor::Options::minUnsupportedPx(std::size_t frame_pixels) const
{
  return static_cast<std::size_t>(std::llround(sampling.min_unsupported_share * static_cast<double>(frame_pixels)));
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::paper(double disparity_scale)
{
  if (!(disparity_scale > 0.0))
    throw InputError("disparity_scale must be > 0");
  Options options;
  options.sampling.sample_count = 2000;
  options.sampling.window_px = 5;
  options.depth_scale = 1.0;
  options.ransac.normal_weight = 1.0;
  options.sigma_px = 5.0 / disparity_scale;
  options.threshold_sigmas = 1.0;
  options.ransac.clustered_fraction = 0.8;
  options.refit.enabled = false;
  return options;
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::defaults(double disparity_scale)
{
  Options options = paper(disparity_scale);
  // Each difference from paper() is measured in docs/plane_candidates.md.
  options.depth_scale = 100.0;  // normals that tell facades apart (docs/normal_weight.md)
  options.sigma_px = 0.2;       // a disparity noise model in pixels, not the camera's raw units
  options.threshold_sigmas = 2.5;
  options.ransac.clustered_fraction = 0.97;  // the paper's 80 % leaves small facades unsampled
  options.ransac.max_planes = 20;
  options.refit.enabled = true;
  options.sampling.rounds = 2;
  options.split.enabled = true;  // far facades at similar disparity share one candidate otherwise
  options.split.resplit = true;  // and a candidate can grow over two facades after the split step
  options.refit.min_support_share = 300.0 / (500.0 * 312.0);  // 0.19 %: 300 px at 500×312
  return options;
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::preset(const std::string& name,
                                                                          double disparity_scale)
{
  if (name == "paper")
    return paper(disparity_scale);
  if (name == "default")
    return defaults(disparity_scale);
  throw InputError("unknown preset '" + name + "' (expected paper or default)");
}

/// What extract() keeps from one call to the next: its full-frame buffers. Allocated afresh for every frame they
/// cost more in page faults than the stage's work (docs/benchmarks.md).
struct PlaneCandidateExtractor::Workspace
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;  ///< extract(disparity)'s (u, v, -D) cloud
  Lattice lattice, coarse;
  PassBuffers coarse_buffers, full_buffers;
  std::vector<char> taken;  ///< unsupportedPixels()'s
};

PlaneCandidateExtractor::PlaneCandidateExtractor() : PlaneCandidateExtractor(Options()) {}

PlaneCandidateExtractor::PlaneCandidateExtractor(const Options& options)
    : options_(options), workspace_(std::make_unique<Workspace>())
{
}

PlaneCandidateExtractor::~PlaneCandidateExtractor() = default;

PlaneCandidateExtractor::PlaneCandidateExtractor(const PlaneCandidateExtractor& other)
    : PlaneCandidateExtractor(other.options_)
{
}

PlaneCandidateExtractor& PlaneCandidateExtractor::operator=(const PlaneCandidateExtractor& other)
{
  options_ = other.options_;  // the buffers stay this one's
  return *this;
}

PlaneCandidateExtractor::PlaneCandidateExtractor(PlaneCandidateExtractor&&) noexcept = default;
PlaneCandidateExtractor& PlaneCandidateExtractor::operator=(PlaneCandidateExtractor&&) noexcept = default;

PlaneCandidates PlaneCandidateExtractor::extract(const cv::Mat& disparity_px,
                                                 const std::optional<StereoCalibration>& calibration)
{
  options_.validate();
  Workspace& workspace = this->workspace();
  if (!workspace.cloud)
    workspace.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  uvdCloudFromDisparity(disparity_px, options_.depth_scale, *workspace.cloud);
  return extract(workspace.cloud, calibration, workspace);
}

PlaneCandidates PlaneCandidateExtractor::extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                                                 const std::optional<StereoCalibration>& calibration)
{
  options_.validate();
  return extract(uvd_cloud, calibration, workspace());
}

PlaneCandidateExtractor::Workspace& PlaneCandidateExtractor::workspace()
{
  if (!workspace_)  // moved from
    workspace_ = std::make_unique<Workspace>();
  return *workspace_;
}

/// Both public overloads, on options they have validated.
PlaneCandidates PlaneCandidateExtractor::extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                                                 const std::optional<StereoCalibration>& calibration,
                                                 Workspace& workspace) const
{
  if (calibration)
    calibration->validate();
  if (!uvd_cloud || uvd_cloud->empty() || !uvd_cloud->isOrganized())
    throw InputError("PlaneCandidateExtractor: the (u, v, -D) cloud must be organised and non-empty");

  PlaneCandidates result;
  result.threshold_px = options_.thresholdPx();
  result.frame_size = cv::Size(static_cast<int>(uvd_cloud->width), static_cast<int>(uvd_cloud->height));

  auto start = Clock::now();
  makeLattice(*uvd_cloud, options_.depth_scale, options_.refit.enabled ? options_.refit.smoothing_px : 0,
              workspace.lattice);
  workspace.lattice.subsample(kCoarseStride, workspace.coarse);
  const Lattice& lattice = workspace.lattice;
  const Lattice& coarse = workspace.coarse;
  result.refit_ms += msSince(start);

  CandidateSet set;
  std::vector<pcl::Indices> support;
  Refitter refitter(options_, coarse, lattice, workspace.coarse_buffers, workspace.full_buffers);
  pcl::IndicesPtr pixels;  // null: every pixel
  for (int round = 0; round < options_.sampling.rounds; ++round) {
    // Later rounds look again at what no candidate explains: a facade whose samples RANSAC had merged with clutter
    // into a poor candidate, which the refit then shed.
    // The coarse lattice is enough to find them; it holds a quarter of the pixels, hence the factor.
    if (round > 0) {
      refitter.coarseSupport(set, support);
      pixels = unsupportedPixels(coarse, support, workspace.taken);
      if (pixels->size() * kCoarseStride * kCoarseStride < options_.minUnsupportedPx(uvd_cloud->size()))
        break;
    }
    const int room = options_.ransac.max_planes - static_cast<int>(set.size());
    RansacRound found = ransacRound(uvd_cloud, pixels, options_, options_.seed + static_cast<unsigned>(round), room);
    // Each round's samples come sorted (ValidPointSampler), so the union stays sorted by merging.
    const auto merged = static_cast<std::ptrdiff_t>(result.samples.size());
    result.samples.insert(result.samples.end(), found.samples.begin(), found.samples.end());
    std::inplace_merge(result.samples.begin(), result.samples.begin() + merged, result.samples.end());
    result.usable_samples += found.usable;
    result.clustered_samples += found.clustered;
    result.stop = found.stop;
    result.sample_ms += found.sample_ms;
    result.normals_ms += found.normals_ms;
    result.ransac_ms += found.ransac_ms;
    if (found.planes.empty())
      break;
    set.append(found.planes, found.consensus, options_.thresholdPx());
    start = Clock::now();
    refitter.refit(set);
    result.refit_ms += msSince(start);
    if (static_cast<int>(set.size()) >= options_.ransac.max_planes)
      break;
  }
  start = Clock::now();
  refitter.settle(set, calibration);
  // Each candidate's final fit leaves out the strips where it and another candidate shared pixels by their noise.
  std::vector<pcl::Indices> left_out;
  const std::vector<PlaneFit> fits = refitter.finalFits(set, support, left_out);
  result.refit_ms += msSince(start);
  result.samples.erase(std::unique(result.samples.begin(), result.samples.end()), result.samples.end());

  for (std::size_t k = 0; k < set.size(); ++k) {
    // A candidate that explains almost nothing once the others have their pixels is noise, not a facade.
    if (support[k].size() < options_.minSupportPx(uvd_cloud->size()))
      continue;
    PlaneCandidate candidate;
    candidate.id = static_cast<int>(result.planes.size()) + 1;
    candidate.plane = set[k].plane;
    candidate.sample_inliers.indices = std::move(set[k].consensus);
    candidate.support.indices = std::move(support[k]);
    candidate.fit_left_out.indices = std::move(left_out[k]);
    // With the refit, the plane is the least-squares fit of its full-resolution support, the fit the covariance
    // describes (the passes before ran on the coarse lattice, a quarter of the pixels: keeping their plane beside
    // this covariance would understate its spread fourfold). Under `paper` the plane stays RANSAC's; the
    // covariance still describes a least-squares fit of its support.
    Plane support_fit;
    if (fits[k].solve(support_fit, candidate.covariance, candidate.residual_rms_px)) {
      // The support is the pixels within the threshold of the plane: a least-squares covariance of them alone
      // would describe a spread the threshold cut short (1.3× too narrow in σ for a facade at 30 m, plane_fit.h).
      candidate.covariance *= bandLimitedCovarianceFactor(candidate.residual_rms_px, options_.thresholdPx());
      if (options_.refit.enabled)
        candidate.plane = support_fit;
    }
    result.planes.push_back(std::move(candidate));
  }
  return result;
}

cv::Mat supportLabels(const PlaneCandidates& candidates)
{
  cv::Mat labels(candidates.frame_size, CV_16UC1, cv::Scalar(0));
  auto* out = labels.ptr<std::uint16_t>();
  for (const auto& candidate : candidates.planes)
    for (const auto i : candidate.support.indices)
      out[i] = static_cast<std::uint16_t>(candidate.id);
  return labels;
}

}  // namespace facade
