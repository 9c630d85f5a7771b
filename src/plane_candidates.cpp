#include "facade/plane_candidates.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <pcl/sample_consensus/ransac.h>

#include "facade/errors.h"
#include "facade/sac_model_normal_weighted_plane.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"

namespace facade {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Least squares of D = a'u + b'v + c' from running sums, with the covariance of (a', b', c').
class PlaneFit
{
public:
  void add(double u, double v, double d)
  {
    ++n_;
    su_ += u, sv_ += v, sd_ += d;
    suu_ += u * u, suv_ += u * v, svv_ += v * v;
    sud_ += u * d, svd_ += v * d, sdd_ += d * d;
  }
  std::size_t count() const { return n_; }

  /// False when the points do not determine a plane (fewer than 4, or collinear in the image).
  bool solve(Plane& plane, Eigen::Matrix3d& covariance, double& rms_px) const
  {
    if (n_ < 4)
      return false;
    const double n = static_cast<double>(n_);
    const double mu = su_ / n, mv = sv_ / n, md = sd_ / n;
    // Centred normal equations for (a', b'); c' follows from the means.
    Eigen::Matrix2d m;
    m << suu_ - n * mu * mu, suv_ - n * mu * mv, suv_ - n * mu * mv, svv_ - n * mv * mv;
    const Eigen::Vector2d rhs(sud_ - n * mu * md, svd_ - n * mv * md);
    const double det = m.determinant();
    if (!(det > 1e-9 * std::max(1.0, m.trace() * m.trace())))
      return false;
    const Eigen::Matrix2d m_inv = m.inverse();
    const Eigen::Vector2d ab = m_inv * rhs;
    const double c = md - ab[0] * mu - ab[1] * mv;
    plane = Plane(ab[0], ab[1], c);
    const double rss = std::max(0.0, (sdd_ - n * md * md) - ab.dot(rhs));
    rms_px = std::sqrt(rss / n);
    const double sigma2 = rss / std::max(1.0, n - 3.0);
    // Cov(a, b) = σ² M⁻¹, Var(mean D) = σ²/n, and c' = D̄ - a'ū - b'v̄.
    Eigen::Matrix3d centred = Eigen::Matrix3d::Zero();
    centred.topLeftCorner<2, 2>() = sigma2 * m_inv;
    centred(2, 2) = sigma2 / n;
    Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity();
    jacobian(2, 0) = -mu;
    jacobian(2, 1) = -mv;
    covariance = jacobian * centred * jacobian.transpose();
    return true;
  }

private:
  std::size_t n_ = 0;
  double su_ = 0, sv_ = 0, sd_ = 0, suu_ = 0, suv_ = 0, svv_ = 0, sud_ = 0, svd_ = 0, sdd_ = 0;
};

/// One pass over the lattice: each valid pixel joins the candidate with the smallest disparity residual, when that
/// residual is below \p threshold_px. Returns one fit per plane and, when asked, the pixels of each.
std::vector<PlaneFit> fitNearestSupport(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale,
                                        const std::vector<Plane>& planes, double threshold_px,
                                        std::vector<pcl::Indices>* support)
{
  std::vector<PlaneFit> fits(planes.size());
  if (support)
    support->assign(planes.size(), {});
  const int width = static_cast<int>(cloud.width);
  const double inv_scale = 1.0 / depth_scale;
  std::vector<double> row_offset(planes.size());
  for (int v = 0; v < static_cast<int>(cloud.height); ++v) {
    for (std::size_t k = 0; k < planes.size(); ++k)
      row_offset[k] = planes[k].b() * v + planes[k].c();
    const pcl::PointXYZ* row = &cloud[static_cast<std::size_t>(v) * width];
    for (int u = 0; u < width; ++u) {
      const float z = row[u].z;
      if (!std::isfinite(z))
        continue;
      const double d = -z * inv_scale;
      double best = threshold_px;
      std::size_t owner = planes.size();
      for (std::size_t k = 0; k < planes.size(); ++k) {
        const double residual = std::abs(planes[k].a() * u + row_offset[k] - d);
        if (residual < best) {
          best = residual;
          owner = k;
        }
      }
      if (owner == planes.size())
        continue;
      fits[owner].add(u, v, d);
      if (support)
        (*support)[owner].push_back(v * width + u);
    }
  }
  return fits;
}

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
  if (sample_count < 3)
    fail("sample_count must be >= 3");
  if (window_px < 3 || window_px % 2 == 0)
    fail("window_px must be odd and >= 3");
  if (min_neighbours < 3)
    fail("min_neighbours must be >= 3");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    fail("depth_scale must be finite and > 0");
  if (!(normal_weight >= 0.0 && normal_weight <= 1.0))
    fail("normal_weight must be in [0, 1]");
  if (!(thresholdPx() > 0.0) || !std::isfinite(thresholdPx()))
    fail("sigma_px · threshold_sigmas must be finite and > 0");
  if (!(clustered_fraction > 0.0 && clustered_fraction <= 1.0))
    fail("clustered_fraction must be in (0, 1]");
  if (max_iterations < 1)
    fail("max_iterations must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0))
    fail("confidence must be in (0, 1)");
  if (min_inliers < 3)
    fail("min_inliers must be >= 3");
  if (max_planes < 1)
    fail("max_planes must be >= 1");
  if (refit_iterations < 1)
    fail("refit_iterations must be >= 1");
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::paper(double disparity_scale)
{
  if (!(disparity_scale > 0.0))
    throw InputError("disparity_scale must be > 0");
  Options options;
  options.sample_count = 2000;
  options.window_px = 5;
  options.depth_scale = 1.0;
  options.normal_weight = 1.0;
  options.sigma_px = 5.0 / disparity_scale;
  options.threshold_sigmas = 1.0;
  options.clustered_fraction = 0.8;
  options.refit = false;
  return options;
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::defaults(double disparity_scale)
{
  Options options = paper(disparity_scale);
  // A disparity noise model of the camera rather than its raw units: docs/plane_candidates.md.
  options.sigma_px = 0.2;
  options.threshold_sigmas = 2.5;
  options.clustered_fraction = 0.9;
  options.refit = true;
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

PlaneCandidates PlaneCandidateExtractor::extract(const cv::Mat& disparity_px,
                                                 const std::optional<StereoCalibration>& calibration) const
{
  options_.validate();
  const auto cloud =
      std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(uvdCloudFromDisparity(disparity_px, options_.depth_scale));
  return extract(cloud, calibration);
}

PlaneCandidates PlaneCandidateExtractor::extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                                                 const std::optional<StereoCalibration>& calibration) const
{
  options_.validate();
  if (calibration)
    calibration->validate();
  if (!uvd_cloud || uvd_cloud->empty() || !uvd_cloud->isOrganized())
    throw InputError("PlaneCandidateExtractor: the (u, v, -D) cloud must be organised and non-empty");

  PlaneCandidates result;
  result.threshold_px = options_.thresholdPx();
  result.frame_size = cv::Size(static_cast<int>(uvd_cloud->width), static_cast<int>(uvd_cloud->height));

  auto start = Clock::now();
  ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(uvd_cloud);
  sampler.setSample(options_.sample_count);
  sampler.setSeed(options_.seed);
  sampler.filter(result.samples);
  result.sample_ms = msSince(start);

  start = Clock::now();
  pcl::PointCloud<pcl::Normal> normals;
  if (!result.samples.empty()) {
    WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
    estimator.setInputCloud(uvd_cloud);
    estimator.setIndices(std::make_shared<pcl::Indices>(result.samples));
    estimator.setWindowSize(options_.window_px);
    estimator.setMinNeighbours(options_.min_neighbours);
    estimator.compute(normals);
  }
  // RANSAC runs on the compact sub-cloud of samples with a finite normal; lattice_index maps it back.
  auto sub_cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto sub_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  std::vector<pcl::index_t> lattice_index;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (!std::isfinite(normals[i].normal_x))
      continue;
    sub_cloud->push_back((*uvd_cloud)[result.samples[i]]);
    sub_normals->push_back(normals[i]);
    lattice_index.push_back(result.samples[i]);
  }
  result.usable_samples = sub_cloud->size();
  result.normals_ms = msSince(start);

  start = Clock::now();
  if (result.usable_samples < options_.min_inliers) {
    result.stop = CandidateStop::TooFewSamples;
    return result;
  }
  using Model = SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>;
  const auto model = std::make_shared<Model>(sub_cloud);
  model->setInputNormals(sub_normals);
  model->setDepthScale(options_.depth_scale);
  model->setNormalDistanceWeight(options_.normal_weight);
  model->setSeed(options_.seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, options_.thresholdPx());
  ransac.setMaxIterations(options_.max_iterations);
  ransac.setProbability(options_.confidence);

  pcl::Indices remaining(result.usable_samples);
  for (std::size_t i = 0; i < remaining.size(); ++i)
    remaining[i] = static_cast<pcl::index_t>(i);
  const auto target = static_cast<std::size_t>(std::ceil(options_.clustered_fraction * result.usable_samples));
  std::vector<Eigen::VectorXf> models;
  std::vector<pcl::Indices> consensus_sets;
  for (;;) {
    if (result.clustered_samples >= target) {
      result.stop = CandidateStop::Clustered;
      break;
    }
    if (static_cast<int>(models.size()) >= options_.max_planes) {
      result.stop = CandidateStop::MaxPlanes;
      break;
    }
    pcl::Indices inliers;
    if (remaining.size() >= options_.min_inliers) {
      model->setIndices(remaining);
      if (ransac.computeModel())
        ransac.getInliers(inliers);
    }
    if (inliers.size() < options_.min_inliers) {
      result.stop = CandidateStop::NoConsensus;
      break;
    }
    Eigen::VectorXf coefficients;
    ransac.getModelCoefficients(coefficients);
    models.push_back(coefficients);
    std::sort(inliers.begin(), inliers.end());
    pcl::Indices rest;
    rest.reserve(remaining.size() - inliers.size());
    std::set_difference(remaining.begin(), remaining.end(), inliers.begin(), inliers.end(), std::back_inserter(rest));
    remaining.swap(rest);
    result.clustered_samples += inliers.size();
    consensus_sets.push_back(std::move(inliers));
  }
  result.ransac_ms = msSince(start);

  start = Clock::now();
  const double threshold = options_.thresholdPx();
  std::vector<Plane> planes;
  for (const auto& coefficients : models)
    planes.push_back(Plane::fromUvdCoefficients(coefficients.cast<double>(), options_.depth_scale));
  // Each refit pass fits every candidate to the pixels it explains best; exclusive assignment keeps the band of a
  // neighbouring facade (or of the ground) near an intersection line out of the fit.
  const int passes = options_.refit ? options_.refit_iterations : 0;
  for (int pass = 0; pass < passes; ++pass) {
    const auto fits = fitNearestSupport(*uvd_cloud, options_.depth_scale, planes, threshold, nullptr);
    for (std::size_t k = 0; k < planes.size(); ++k) {
      Plane refitted;
      Eigen::Matrix3d covariance;
      double rms = 0.0;
      if (fits[k].solve(refitted, covariance, rms))
        planes[k] = refitted;
    }
  }
  std::vector<pcl::Indices> support;
  const auto fits = fitNearestSupport(*uvd_cloud, options_.depth_scale, planes, threshold, &support);
  for (std::size_t k = 0; k < planes.size(); ++k) {
    PlaneCandidate candidate;
    candidate.id = static_cast<int>(k) + 1;
    candidate.plane = planes[k];
    for (const auto i : consensus_sets[k])
      candidate.sample_inliers.indices.push_back(lattice_index[i]);
    std::sort(candidate.sample_inliers.indices.begin(), candidate.sample_inliers.indices.end());
    candidate.support.indices = std::move(support[k]);
    // Under `paper` the plane stays RANSAC's; the covariance still describes a least-squares fit of its support.
    Plane support_fit;
    candidate.covariance = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
    candidate.residual_rms_px = std::numeric_limits<double>::quiet_NaN();
    fits[k].solve(support_fit, candidate.covariance, candidate.residual_rms_px);
    candidate.normal_uvd = candidate.plane.uvdNormal(options_.depth_scale);
    candidate.coefficients = candidate.plane.toModelCoefficients(options_.depth_scale);
    if (calibration)
      candidate.metric = candidate.plane.metric(*calibration);
    result.planes.push_back(std::move(candidate));
  }
  result.refit_ms = msSince(start);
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
