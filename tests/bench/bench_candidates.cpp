/// \file bench_candidates.cpp
/// \brief The candidate-plane stage (lift, sample, normals, whole extraction under `default` and `paper`) next to
/// PCL's own pipelines on the metric cloud of the same frame: IntegralImageNormalEstimation +
/// OrganizedMultiPlaneSegmentation, and iterated SACSegmentationFromNormals (SACMODEL_NORMAL_PLANE).
///
/// One synthetic frame (noisy mode, seed kSceneSeed) at 500×312 and at 2× and 4× the pixel count, single-threaded.
/// Beside the time, every plane-finding benchmark reports its accuracy as counters: over the ground-truth facades
/// within kScoredMaxDistanceM covering at least kScoredMinFrameFraction of the frame, the smallest metric dihedral
/// angle between the facade's exact plane and any plane found (mean, max, and how many are within kFoundWithinDeg).
/// Results, parameters and command lines: docs/benchmarks.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <pcl/console/print.h>
#include <Eigen/Core>
#include <opencv2/core/utility.hpp>

#include "facade/pcl_baselines.h"
#include "facade/plane.h"
#include "facade/plane_candidates.h"
#include "facade/synthetic_scene.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"

#include "bench_sizes.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Extractor = facade::PlaneCandidateExtractor;

// ---- the frame ----
// The lowest seed whose scene has at least two scored facades (within 15 m, >= 2 % of the frame) at least 20° apart
// (so one plane cannot stand for both) and one of them beyond 8 m (where stereo depth noise matters): chosen by the
// scene alone, not by how any method does on it.
constexpr unsigned kSceneSeed = 14;
constexpr double kDisparityScale = 16.0;  // the simulated camera's 1/16 px steps, as for a 16-bit map
constexpr double kScoredMaxDistanceM = 15.0;
constexpr double kScoredMinFrameFraction = 0.02;
constexpr double kFoundWithinDeg = 2.0;
constexpr int kMinScoredFacades = 2;
constexpr double kMinScoredSeparationDeg = 20.0;

using facade::bench::kSizes;

// ---- PCL baselines: facade::PclPlaneBaseline with its stated parameters (docs/benchmarks.md) ----

/// One rendered frame and everything the benchmarks need from it, built once per size.
struct Frame
{
  facade::SyntheticScene scene;
  Cloud::ConstPtr uvd;     ///< (u, v, -depth_scale·D) with the `default` preset's depth_scale, for the stage rows
  Cloud::ConstPtr metric;  ///< metricCloudFromDisparity with the scene's calibration
  pcl::Indices samples;    ///< the `default` preset's 2000 samples, for BM_Normals
  std::vector<Eigen::Vector3d> scored_normals;  ///< exact metric normals of the scored facades
  int pixels = 0;
};

Extractor::Options defaultOptions()
{
  return Extractor::Options::defaults(kDisparityScale);
}

const Frame& frame(std::size_t size_index)
{
  static std::array<std::unique_ptr<Frame>, kSizes.size()> frames;
  auto& slot = frames[size_index];
  if (slot)
    return *slot;
  slot = std::make_unique<Frame>();
  Frame& f = *slot;
  facade::SyntheticSceneGenerator::Options options;
  options.width = kSizes[size_index].width;
  options.height = kSizes[size_index].height;
  options.mode = facade::SyntheticSceneGenerator::Mode::Noisy;
  options.seed = kSceneSeed;
  f.scene = facade::SyntheticSceneGenerator(options).generate();
  f.pixels = options.width * options.height;
  const Extractor::Options extraction = defaultOptions();
  f.uvd = std::make_shared<Cloud>(facade::uvdCloudFromDisparity(f.scene.disparity, extraction.depth_scale));
  f.metric = std::make_shared<Cloud>(facade::metricCloudFromDisparity(f.scene.disparity, f.scene.calibration));
  facade::ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(f.uvd);
  sampler.setSample(extraction.sampling.sample_count);
  sampler.setSeed(extraction.seed);
  sampler.filter(f.samples);
  for (const auto& truth : f.scene.facades)
    if (truth.distance_m <= kScoredMaxDistanceM && truth.pixels >= kScoredMinFrameFraction * f.pixels)
      f.scored_normals.push_back(truth.metric.normal);
  return f;
}

/// Fetches the frame, or marks the benchmark as failed when the scene no longer has what the comparison needs.
const Frame* frameOrSkip(benchmark::State& state, std::size_t size_index)
{
  const Frame& f = frame(size_index);
  double separation_deg = 0.0;
  for (std::size_t i = 0; i < f.scored_normals.size(); ++i)
    for (std::size_t j = i + 1; j < f.scored_normals.size(); ++j)
      separation_deg = std::max(separation_deg, facade::dihedralAngleDeg(f.scored_normals[i], f.scored_normals[j]));
  if (static_cast<int>(f.scored_normals.size()) < kMinScoredFacades || separation_deg < kMinScoredSeparationDeg) {
    state.SkipWithError(
        "the scene of kSceneSeed no longer has 2 facades within 15 m covering >= 2 % of the frame "
        "and 20 degrees apart: choose a new seed by the rule in docs/benchmarks.md");
    return nullptr;
  }
  return &f;
}

/// Accuracy counters of a set of found metric plane normals against the frame's scored facades.
void reportAccuracy(benchmark::State& state, const Frame& f, const std::vector<Eigen::Vector3d>& found)
{
  double sum_deg = 0.0, max_deg = 0.0;
  int within = 0;
  for (const auto& truth : f.scored_normals) {
    double best_deg = 90.0;
    for (const auto& normal : found)
      best_deg = std::min(best_deg, facade::dihedralAngleDeg(normal, truth));
    sum_deg += best_deg;
    max_deg = std::max(max_deg, best_deg);
    within += best_deg <= kFoundWithinDeg ? 1 : 0;
  }
  state.counters["angle_mean_deg"] = sum_deg / static_cast<double>(f.scored_normals.size());
  state.counters["angle_max_deg"] = max_deg;
  state.counters["within_2deg"] = within;
  state.counters["facades"] = static_cast<double>(f.scored_normals.size());
  state.counters["planes"] = static_cast<double>(found.size());
}

benchmark::Counter perIteration(double total)
{
  return benchmark::Counter(total, benchmark::Counter::kAvgIterations);
}

// ---- this library ----

void bmLift(benchmark::State& state, std::size_t size_index)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  const double depth_scale = defaultOptions().depth_scale;
  for (auto _ : state)
    benchmark::DoNotOptimize(facade::uvdCloudFromDisparity(f->scene.disparity, depth_scale));
}

// The input of the PCL baselines, timed apart as BM_Lift is for the library.
void bmMetricLift(benchmark::State& state, std::size_t size_index)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  for (auto _ : state)
    benchmark::DoNotOptimize(facade::metricCloudFromDisparity(f->scene.disparity, f->scene.calibration));
}

void bmSample(benchmark::State& state, std::size_t size_index)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  const Extractor::Options options = defaultOptions();
  facade::ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(f->uvd);
  sampler.setSample(options.sampling.sample_count);
  sampler.setSeed(options.seed);
  pcl::Indices samples;
  for (auto _ : state) {
    sampler.filter(samples);
    benchmark::DoNotOptimize(samples.data());
  }
  state.counters["samples"] = static_cast<double>(samples.size());
}

void bmNormals(benchmark::State& state, std::size_t size_index)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  const Extractor::Options options = defaultOptions();
  facade::WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setInputCloud(f->uvd);
  estimator.setIndices(std::make_shared<pcl::Indices>(f->samples));
  estimator.setWindowSize(options.sampling.window_px);
  estimator.setMinNeighbours(options.sampling.min_neighbours);
  Normals normals;
  for (auto _ : state) {
    estimator.compute(normals);
    benchmark::DoNotOptimize(normals.data());
  }
  state.counters["normals"] = static_cast<double>(normals.size());
}

void bmCandidates(benchmark::State& state, std::size_t size_index, const Extractor::Options& options)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  // Each preset lifts with its own depth_scale (the cloud extract() expects), outside the timed loop as in BM_Lift.
  const Cloud::ConstPtr uvd =
      std::make_shared<Cloud>(facade::uvdCloudFromDisparity(f->scene.disparity, options.depth_scale));
  Extractor extractor(options);
  facade::PlaneCandidates found;
  double sample_ms = 0.0, normals_ms = 0.0, ransac_ms = 0.0, refit_ms = 0.0;
  for (auto _ : state) {
    found = extractor.extract(uvd, f->scene.calibration);
    sample_ms += found.sample_ms;
    normals_ms += found.normals_ms;
    ransac_ms += found.ransac_ms;
    refit_ms += found.refit_ms;
  }
  state.counters["sample_ms"] = perIteration(sample_ms);
  state.counters["normals_ms"] = perIteration(normals_ms);
  state.counters["ransac_ms"] = perIteration(ransac_ms);
  state.counters["refit_ms"] = perIteration(refit_ms);
  std::vector<Eigen::Vector3d> normals;
  for (const auto& candidate : found.planes)
    normals.push_back(candidate.plane.metric(f->scene.calibration).normal);
  reportAccuracy(state, *f, normals);
}

// ---- PCL's pipelines on the metric cloud ----

// PclPlaneBaseline::segment(): the metric back-projection, IntegralImageNormalEstimation, then
// OrganizedMultiPlaneSegmentation::segment() + refine() or iterated SACSegmentationFromNormals, and the label map.
void bmPclBaseline(benchmark::State& state, std::size_t size_index, const facade::PclPlaneBaseline::Options& options)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  const facade::PclPlaneBaseline baseline(options);
  facade::BaselineSegmentation found;
  double normals_ms = 0.0, segmentation_ms = 0.0;
  for (auto _ : state) {
    found = baseline.segment(f->scene.disparity, f->scene.calibration);
    normals_ms += found.normals_ms;
    segmentation_ms += found.segmentation_ms;
  }
  state.counters["normals_ms"] = perIteration(normals_ms);
  state.counters["segment_ms"] = perIteration(segmentation_ms);
  std::vector<Eigen::Vector3d> normals;
  for (const facade::MetricPlane& plane : found.metric)
    normals.push_back(plane.normal);
  reportAccuracy(state, *f, normals);
}

void registerAll()
{
  const auto add = [](const std::string& name, std::size_t size_index, auto&& fn) {
    benchmark::RegisterBenchmark((name + "/" + kSizes[size_index].name).c_str(), fn, size_index)
        ->Unit(benchmark::kMillisecond);
  };
  const Extractor::Options default_options = Extractor::Options::defaults(kDisparityScale);
  const Extractor::Options paper_options = Extractor::Options::paper(kDisparityScale);
  for (std::size_t i = 0; i < kSizes.size(); ++i) {
    add("BM_Lift", i, bmLift);
    add("BM_MetricLift", i, bmMetricLift);
    add("BM_Sample", i, bmSample);
    add("BM_Normals", i, bmNormals);
    add("BM_CandidatesDefault", i,
        [default_options](benchmark::State& state, std::size_t s) { bmCandidates(state, s, default_options); });
    add("BM_CandidatesPaper", i,
        [paper_options](benchmark::State& state, std::size_t s) { bmCandidates(state, s, paper_options); });
    add("BM_PclOrganizedMultiPlane", i, [](benchmark::State& state, std::size_t s) {
      bmPclBaseline(state, s, facade::PclPlaneBaseline::Options::organized());
    });
    add("BM_PclSacNormalPlane", i, [](benchmark::State& state, std::size_t s) {
      bmPclBaseline(state, s, facade::PclPlaneBaseline::Options::sacNormals());
    });
  }
}

}  // namespace

int main(int argc, char** argv)
{
  cv::setNumThreads(1);
  // OMPS and SAC warn on frames where a step finds nothing; the counters say what was found.
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
