#include "candidate_ransac.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <pcl/sample_consensus/ransac.h>

#include "facade/errors.h"
#include "facade/sac_model_normal_weighted_plane.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"
#include "stopwatch.h"

namespace facade::detail {

namespace {

using Options = PlaneCandidateExtractor::Options;

}  // namespace

/// §4.2 on the pixels \p pixels of the cloud (all of them when null): sample, normals, then RANSAC and removal
/// until the clustered fraction, no consensus, or \p max_planes.
RansacRound ransacRound(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::IndicesPtr& pixels,
                        const Options& options, unsigned seed, int max_planes)
{
  RansacRound round;
  auto start = Clock::now();
  ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(cloud);
  if (pixels)
    sampler.setIndices(pixels);
  sampler.setSample(options.sampling.sample_count);
  sampler.setSeed(seed);
  sampler.filter(round.samples);
  round.sample_ms = msSince(start);

  start = Clock::now();
  pcl::PointCloud<pcl::Normal> normals;
  if (!round.samples.empty()) {
    WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
    estimator.setInputCloud(cloud);
    estimator.setIndices(std::make_shared<pcl::Indices>(round.samples));
    estimator.setWindowSize(options.sampling.window_px);
    estimator.setMinNeighbours(options.sampling.min_neighbours);
    estimator.compute(normals);
  }
  // RANSAC runs on the compact sub-cloud of samples with a finite normal; lattice_index maps it back.
  auto sub_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto sub_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  std::vector<pcl::index_t> lattice_index;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (!std::isfinite(normals[i].normal_x))
      continue;
    sub_cloud->push_back((*cloud)[round.samples[i]]);
    sub_normals->push_back(normals[i]);
    lattice_index.push_back(round.samples[i]);
  }
  round.usable = sub_cloud->size();
  round.normals_ms = msSince(start);

  start = Clock::now();
  if (round.usable < options.ransac.min_inliers) {
    round.stop = CandidateStop::TooFewSamples;
    return round;
  }
  using Model = SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>;
  const auto model = std::make_shared<Model>(sub_cloud);
  model->setInputNormals(sub_normals);
  model->setDepthScale(options.depth_scale);
  model->setNormalDistanceWeight(options.ransac.normal_weight);
  model->setSeed(seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options.thresholdPx());
  ransac.setMaxIterations(options.ransac.max_iterations);
  ransac.setProbability(options.ransac.confidence);

  pcl::Indices remaining(round.usable);
  for (std::size_t i = 0; i < remaining.size(); ++i)
    remaining[i] = static_cast<pcl::index_t>(i);
  const auto target = static_cast<std::size_t>(std::ceil(options.ransac.clustered_fraction * round.usable));
  for (;;) {
    if (round.clustered >= target) {
      round.stop = CandidateStop::Clustered;
      break;
    }
    if (static_cast<int>(round.planes.size()) >= max_planes) {
      round.stop = CandidateStop::MaxPlanes;
      break;
    }
    pcl::Indices inliers;
    if (remaining.size() >= options.ransac.min_inliers) {
      model->setIndices(remaining);
      model->prepareScoring();
      if (ransac.computeModel())
        ransac.getInliers(inliers);
    }
    if (inliers.size() < options.ransac.min_inliers) {
      round.stop = CandidateStop::NoConsensus;
      break;
    }
    Eigen::VectorXf coefficients;
    ransac.getModelCoefficients(coefficients);
    round.planes.push_back(Plane::fromUvdCoefficients(coefficients.cast<double>(), options.depth_scale));
    std::sort(inliers.begin(), inliers.end());
    pcl::Indices rest;
    rest.reserve(remaining.size() - inliers.size());
    std::set_difference(remaining.begin(), remaining.end(), inliers.begin(), inliers.end(), std::back_inserter(rest));
    remaining.swap(rest);
    round.clustered += inliers.size();
    pcl::Indices consensus;
    for (const auto i : inliers)
      consensus.push_back(lattice_index[i]);
    std::sort(consensus.begin(), consensus.end());
    round.consensus.push_back(std::move(consensus));
  }
  round.ransac_ms = msSince(start);
  return round;
}

/// Valid points of \p lattice (as frame lattice indices) that no candidate supports; \p taken is scratch.
pcl::IndicesPtr unsupportedPixels(const Lattice& lattice, const std::vector<pcl::Indices>& support,
                                  std::vector<char>& taken)
{
  taken.assign(
      static_cast<std::size_t>(lattice.frame_width) * static_cast<std::size_t>(lattice.disparity.rows * lattice.stride),
      0);
  for (const auto& pixels : support)
    for (const auto i : pixels)
      taken[i] = 1;
  auto free = std::make_shared<pcl::Indices>();
  for (int y = 0; y < lattice.disparity.rows; ++y) {
    const float* d = lattice.disparity.ptr<float>(y);
    const pcl::index_t frame_row = static_cast<pcl::index_t>(lattice.stride * y) * lattice.frame_width;
    for (int x = 0; x < lattice.disparity.cols; ++x) {
      const pcl::index_t frame_index = frame_row + lattice.stride * x;
      if (!taken[static_cast<std::size_t>(frame_index)] && std::isfinite(d[x]))
        free->push_back(frame_index);
    }
  }
  return free;
}

}  // namespace facade::detail
