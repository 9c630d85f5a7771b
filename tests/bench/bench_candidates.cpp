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
#include <chrono>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <pcl/common/angles.h>
#include <pcl/console/print.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/segmentation/organized_multi_plane_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <Eigen/Core>
#include <opencv2/core/utility.hpp>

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
using Clock = std::chrono::steady_clock;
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

// ---- PCL baselines (metric cloud, metres); the reasons for each value are in docs/benchmarks.md ----
// IntegralImageNormalEstimation, COVARIANCE_MATRIX.
constexpr float kIntegralMaxDepthChangeFactor = 0.2f;  // neighbour depth step > 0.2·(z + 1)·2 m is an edge
constexpr float kIntegralNormalSmoothingPx = 20.0f;    // window side in pixels (PCL's default: 10)
// OrganizedMultiPlaneSegmentation.
constexpr double kOrganizedMinInliersFraction = 0.005;  // of the frame's pixels: 780 at 500×312
constexpr double kOrganizedAngularThresholdDeg = 5.0;
constexpr double kOrganizedDistanceThresholdM = 0.02;  // PCL's default; OMPS scales it by z² (depth-dependent)
constexpr double kOrganizedMaxCurvature = 0.2;
// Iterated SACSegmentationFromNormals, SACMODEL_NORMAL_PLANE, SAC_RANSAC, on the integral-image normals.
constexpr double kSacDistanceThresholdM = 0.4;
constexpr double kSacNormalDistanceWeight = 0.1;
constexpr int kSacMaxIterations = 1000;
constexpr double kSacMinInliersFraction = 0.01;  // stop below this share of the frame's pixels: 1560 at 500×312
constexpr int kSacMaxPlanes = 12;                // the extractor's cap under `paper` (Options::max_planes)
constexpr int kPclSerial = -1;                   // PCL's "no OpenMP" thread count for sample consensus

double msSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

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
  sampler.setSample(extraction.sample_count);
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
  sampler.setSample(options.sample_count);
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
  estimator.setWindowSize(options.window_px);
  estimator.setMinNeighbours(options.min_neighbours);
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
  const Extractor extractor(options);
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
    normals.push_back(candidate.metric->normal);
  reportAccuracy(state, *f, normals);
}

// ---- PCL's pipelines on the metric cloud ----

void computeIntegralImageNormals(const Cloud::ConstPtr& metric, Normals& normals)
{
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setNormalEstimationMethod(estimator.COVARIANCE_MATRIX);
  estimator.setMaxDepthChangeFactor(kIntegralMaxDepthChangeFactor);
  estimator.setNormalSmoothingSize(kIntegralNormalSmoothingPx);
  estimator.setInputCloud(metric);
  estimator.compute(normals);
}

Eigen::Vector3d coefficientNormal(const pcl::ModelCoefficients& coefficients)
{
  return Eigen::Vector3d(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
}

// OrganizedMultiPlaneSegmentation::segment() then refine(): segmentAndRefine() without the boundary polygons, which
// a plane finder does not need.
void bmPclOrganizedMultiPlane(benchmark::State& state, std::size_t size_index)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  const auto min_inliers = static_cast<unsigned>(kOrganizedMinInliersFraction * f->pixels);
  std::vector<pcl::ModelCoefficients> coefficients;
  double normals_ms = 0.0, segment_ms = 0.0, refine_ms = 0.0;
  for (auto _ : state) {
    auto start = Clock::now();
    auto normals = std::make_shared<Normals>();
    computeIntegralImageNormals(f->metric, *normals);
    normals_ms += msSince(start);

    start = Clock::now();
    pcl::OrganizedMultiPlaneSegmentation<pcl::PointXYZ, pcl::Normal, pcl::Label> segmentation;
    segmentation.setMinInliers(min_inliers);
    segmentation.setAngularThreshold(pcl::deg2rad(kOrganizedAngularThresholdDeg));
    segmentation.setDistanceThreshold(kOrganizedDistanceThresholdM);
    segmentation.setMaximumCurvature(kOrganizedMaxCurvature);
    segmentation.setInputNormals(normals);
    segmentation.setInputCloud(f->metric);
    std::vector<pcl::PointIndices> inliers, label_indices;
    std::vector<Eigen::Vector4f, Eigen::aligned_allocator<Eigen::Vector4f>> centroids;
    std::vector<Eigen::Matrix3f, Eigen::aligned_allocator<Eigen::Matrix3f>> covariances;
    auto labels = std::make_shared<pcl::PointCloud<pcl::Label>>();
    coefficients.clear();
    segmentation.segment(coefficients, inliers, centroids, covariances, *labels, label_indices);
    segment_ms += msSince(start);

    start = Clock::now();
    segmentation.refine(coefficients, inliers, labels, label_indices);
    refine_ms += msSince(start);
    benchmark::DoNotOptimize(inliers.data());
  }
  state.counters["normals_ms"] = perIteration(normals_ms);
  state.counters["segment_ms"] = perIteration(segment_ms);
  state.counters["refine_ms"] = perIteration(refine_ms);
  std::vector<Eigen::Vector3d> normals;
  for (const auto& c : coefficients)
    normals.push_back(coefficientNormal(c));
  reportAccuracy(state, *f, normals);
}

// Iterated SACSegmentationFromNormals: extract the best plane, remove its inliers, repeat until the best plane has
// fewer than kSacMinInliersFraction of the frame's pixels or kSacMaxPlanes planes were found.
void bmPclSacNormalPlane(benchmark::State& state, std::size_t size_index)
{
  const Frame* f = frameOrSkip(state, size_index);
  if (!f)
    return;
  const auto min_inliers = static_cast<std::size_t>(kSacMinInliersFraction * f->pixels);
  std::vector<pcl::ModelCoefficients> planes;
  double normals_ms = 0.0, sac_ms = 0.0;
  for (auto _ : state) {
    auto start = Clock::now();
    auto normals = std::make_shared<Normals>();
    computeIntegralImageNormals(f->metric, *normals);
    normals_ms += msSince(start);

    start = Clock::now();
    auto remaining = std::make_shared<pcl::Indices>();
    for (std::size_t i = 0; i < f->metric->size(); ++i)
      if (std::isfinite((*f->metric)[i].z) && std::isfinite((*normals)[i].normal_x))
        remaining->push_back(static_cast<pcl::index_t>(i));
    planes.clear();
    while (static_cast<int>(planes.size()) < kSacMaxPlanes && remaining->size() >= min_inliers) {
      pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> segmentation;
      segmentation.setModelType(pcl::SACMODEL_NORMAL_PLANE);
      segmentation.setMethodType(pcl::SAC_RANSAC);
      segmentation.setDistanceThreshold(kSacDistanceThresholdM);
      segmentation.setNormalDistanceWeight(kSacNormalDistanceWeight);
      segmentation.setMaxIterations(kSacMaxIterations);
      segmentation.setOptimizeCoefficients(true);
      segmentation.setNumberOfThreads(kPclSerial);
      segmentation.setInputCloud(f->metric);
      segmentation.setInputNormals(normals);
      segmentation.setIndices(remaining);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      segmentation.segment(inliers, coefficients);
      if (inliers.indices.size() < min_inliers)
        break;
      planes.push_back(coefficients);
      std::sort(inliers.indices.begin(), inliers.indices.end());
      auto rest = std::make_shared<pcl::Indices>();
      rest->reserve(remaining->size() - inliers.indices.size());
      std::set_difference(remaining->begin(), remaining->end(), inliers.indices.begin(), inliers.indices.end(),
                          std::back_inserter(*rest));
      remaining = rest;
    }
    sac_ms += msSince(start);
  }
  state.counters["normals_ms"] = perIteration(normals_ms);
  state.counters["sac_ms"] = perIteration(sac_ms);
  std::vector<Eigen::Vector3d> normals;
  for (const auto& c : planes)
    normals.push_back(coefficientNormal(c));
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
    add("BM_PclOrganizedMultiPlane", i, bmPclOrganizedMultiPlane);
    add("BM_PclSacNormalPlane", i, bmPclSacNormalPlane);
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
