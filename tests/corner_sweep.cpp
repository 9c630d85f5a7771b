#include "corner_sweep.h"

#include <cmath>
#include <limits>
#include <random>

#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include "facade/sac_model_normal_weighted_plane.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"

namespace facade::test {

namespace {

constexpr int kWidth = 500, kHeight = 312;
constexpr std::size_t kSamples = 2000;
constexpr double kThresholdSigmas = 2.5;

double noiseSigmaPx(double distance_m)
{
  return 0.08 + (0.25 - 0.08) * std::min(distance_m, 30.0) / 30.0;
}

// PCL's plane model with its generator reseeded, so every case is reproducible and cases differ.
class SeededPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ>
{
public:
  using pcl::SampleConsensusModelPlane<pcl::PointXYZ>::SampleConsensusModelPlane;
  void setSeed(unsigned seed) { rng_alg_.seed(seed); }
};

// The smaller of the two shares of each facade's samples that the consensus set holds. A plane of one facade
// holds all of it and only the band of the other near the crease, where the two are within the threshold.
double capturedShareOfBoth(const pcl::Indices& inliers, const std::vector<int>& facade_of_sample)
{
  int total[3] = {0, 0, 0}, captured[3] = {0, 0, 0};
  for (const int f : facade_of_sample)
    ++total[f];
  for (const auto i : inliers)
    ++captured[facade_of_sample[i]];
  if (total[1] == 0 || total[2] == 0)
    return 0.0;
  return std::min(static_cast<double>(captured[1]) / total[1], static_cast<double>(captured[2]) / total[2]);
}

}  // namespace

StereoCalibration cornerCalibration()
{
  return {412.6, 0.14, 255.9, 155.8};
}

cv::Mat renderCorner(const CornerCase& c, cv::Mat* facade_of_pixel)
{
  const StereoCalibration calib = cornerCalibration();
  // Convex corner at (0, 0, Z) pointing at the camera: the left facade faces right-forward, the right one
  // left-forward, their normals dihedral_deg apart.
  const double half = 0.5 * c.dihedral_deg * M_PI / 180.0;
  const Eigen::Vector3d corner(0.0, 0.0, c.distance_m);
  const Eigen::Vector3d n_left(std::sin(half), 0.0, std::cos(half));
  const Eigen::Vector3d n_right(-std::sin(half), 0.0, std::cos(half));
  std::mt19937 rng(c.seed * 7919u + 17u);
  std::normal_distribution<double> noise(0.0, noiseSigmaPx(c.distance_m));
  cv::Mat disparity(kHeight, kWidth, CV_32FC1);
  cv::Mat facade(kHeight, kWidth, CV_8UC1);
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const Eigen::Vector3d ray((u - calib.cx_px) / calib.focal_px, (v - calib.cy_px) / calib.focal_px, 1.0);
      const bool left = u < calib.cx_px;
      const Eigen::Vector3d& n = left ? n_left : n_right;
      const double z = n.dot(corner) / n.dot(ray);  // depth where the ray meets the facade
      const double d = std::round((calib.focalBaseline() / z + noise(rng)) * 16.0) / 16.0;
      disparity.at<float>(v, u) = d > 0 ? static_cast<float>(d) : std::numeric_limits<float>::quiet_NaN();
      facade.at<std::uint8_t>(v, u) = left ? 1 : 2;
    }
  if (facade_of_pixel)
    *facade_of_pixel = facade;
  return disparity;
}

CornerOutcome runCorner(const CornerCase& c, double merged_share)
{
  cv::Mat facade;
  const cv::Mat disparity = renderCorner(c, &facade);
  const double threshold_px = kThresholdSigmas * noiseSigmaPx(c.distance_m);

  // Sample and estimate normals on the k-scaled cloud (the normals' frame); both models score the same samples.
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(uvdCloudFromDisparity(disparity, c.depth_scale));
  ValidPointSampler<pcl::PointXYZ> sampler;
  sampler.setInputCloud(cloud);
  sampler.setSample(kSamples);
  sampler.setSeed(c.seed);
  pcl::Indices samples;
  sampler.filter(samples);
  WindowNormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setInputCloud(cloud);
  estimator.setIndices(std::make_shared<pcl::Indices>(samples));
  pcl::PointCloud<pcl::Normal> normals;
  estimator.compute(normals);

  auto sub = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto sub_k1 = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();  // the same points at k = 1 for PCL's model
  auto sub_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  std::vector<int> facade_of_sample;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(normals[i].normal_x))
      continue;
    pcl::PointXYZ p = (*cloud)[samples[i]];
    sub->push_back(p);
    p.z /= static_cast<float>(c.depth_scale);
    sub_k1->push_back(p);
    sub_normals->push_back(normals[i]);
    facade_of_sample.push_back(facade.ptr<std::uint8_t>()[samples[i]]);
  }

  CornerOutcome outcome;
  pcl::Indices inliers;
  // PCL's plain plane on (u, v, -D): its orthogonal distance equals the disparity residual to within the facades'
  // tiny slopes (|∇D| < 0.05), so the same threshold applies.
  const auto plain = std::make_shared<SeededPlaneModel>(sub_k1);
  plain->setSeed(c.seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> plain_ransac(plain, threshold_px);
  if (plain_ransac.computeModel())
    plain_ransac.getInliers(inliers);
  outcome.plain_merged = capturedShareOfBoth(inliers, facade_of_sample) > merged_share;

  using Weighted = SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>;
  const auto weighted = std::make_shared<Weighted>(sub);
  weighted->setInputNormals(sub_normals);
  weighted->setDepthScale(c.depth_scale);
  weighted->setSeed(c.seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> weighted_ransac(weighted, threshold_px);
  inliers.clear();
  if (weighted_ransac.computeModel())
    weighted_ransac.getInliers(inliers);
  outcome.weighted_merged = capturedShareOfBoth(inliers, facade_of_sample) > merged_share;
  return outcome;
}

std::vector<SweepCell> sweepCorners(const std::vector<double>& distances_m, const std::vector<double>& dihedrals_deg,
                                    const std::vector<double>& depth_scales, int seeds)
{
  std::vector<SweepCell> cells;
  for (const double k : depth_scales)
    for (const double distance : distances_m)
      for (const double dihedral : dihedrals_deg) {
        SweepCell cell{distance, dihedral, k};
        for (int s = 1; s <= seeds; ++s) {
          const auto outcome = runCorner({distance, dihedral, k, static_cast<unsigned>(s)});
          ++cell.runs;
          cell.plain_merged += outcome.plain_merged ? 1 : 0;
          cell.weighted_merged += outcome.weighted_merged ? 1 : 0;
        }
        cells.push_back(cell);
      }
  return cells;
}

}  // namespace facade::test
