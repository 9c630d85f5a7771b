#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <pcl/sample_consensus/lmeds.h>
#include <pcl/sample_consensus/msac.h>
#include <pcl/sample_consensus/ransac.h>
#include <Eigen/Dense>

#include "facade/plane.h"
#include "facade/sac_model_normal_weighted_plane.h"

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Model = facade::SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>;

constexpr double kDepthScale = 2.0;

pcl::Normal normalOf(const Eigen::Vector3d& n)
{
  pcl::Normal out;
  out.normal_x = static_cast<float>(n.x());
  out.normal_y = static_cast<float>(n.y());
  out.normal_z = static_cast<float>(n.z());
  return out;
}

// 300 points of `plane` with disparity noise σ = 0.05 px and 100 uniform outliers; normals of the true plane for
// inliers, random for outliers.
struct Scene
{
  Cloud::Ptr cloud = std::make_shared<Cloud>();
  Normals::Ptr normals = std::make_shared<Normals>();
  facade::Plane plane{0.05, -0.02, 12.0};
  std::size_t inliers = 300;
};

Scene makeScene(unsigned seed = 1)
{
  Scene s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 500), v(0, 300), d(1, 40), unit(-1, 1);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (std::size_t i = 0; i < s.inliers + 100; ++i) {
    const double uu = u(rng), vv = v(rng);
    const bool inlier = i < s.inliers;
    const double disparity = inlier ? s.plane.disparityAt(uu, vv) + noise(rng) : d(rng);
    s.cloud->push_back(
        pcl::PointXYZ(static_cast<float>(uu), static_cast<float>(vv), static_cast<float>(-kDepthScale * disparity)));
    const Eigen::Vector3d n =
        inlier ? s.plane.uvdNormal(kDepthScale) : Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    s.normals->push_back(normalOf(n));
  }
  return s;
}

Model::Ptr makeModel(const Scene& s)
{
  auto model = std::make_shared<Model>(s.cloud);
  model->setInputNormals(s.normals);
  model->setDepthScale(kDepthScale);
  return model;
}

Eigen::VectorXf coefficientsOf(const facade::Plane& plane)
{
  return plane.uvdCoefficients(kDepthScale).cast<float>();
}

TEST(SampleConsensusModelNormalWeightedPlane, PointErrorIsEquation17)
{
  // One point 0.3 px off the plane in disparity, its local normal 60° from the model normal: E = (2 - 0.5)·0.3.
  const facade::Plane plane(0.0, 0.0, 10.0);
  Scene s;
  s.cloud->push_back(pcl::PointXYZ(100.0f, 50.0f, static_cast<float>(-kDepthScale * 10.3)));
  const Eigen::Vector3d n_model = plane.uvdNormal(kDepthScale);
  const Eigen::Vector3d n_local = Eigen::AngleAxisd(M_PI / 3.0, Eigen::Vector3d::UnitX()) * n_model;
  s.normals->push_back(normalOf(n_local));
  const auto model = makeModel(s);
  EXPECT_NEAR(model->pointError(coefficientsOf(plane), 0), 1.5 * 0.3, 1e-5);
  model->setNormalDistanceWeight(0.0);  // the plain disparity residual
  EXPECT_NEAR(model->pointError(coefficientsOf(plane), 0), 0.3, 1e-5);
  // Independent of the sign and scale of the coefficients.
  model->setNormalDistanceWeight(1.0);
  EXPECT_NEAR(model->pointError(-3.0f * coefficientsOf(plane), 0), 1.5 * 0.3, 1e-5);
}

TEST(SampleConsensusModelNormalWeightedPlane, NormalDisagreementRejectsNearbyPoints)
{
  // A point 0.6·threshold from the plane: an inlier with an agreeing normal, an outlier with a perpendicular one.
  const facade::Plane plane(0.02, 0.0, 8.0);
  const double threshold = 0.5;
  Scene s;
  for (int i = 0; i < 2; ++i)
    s.cloud->push_back(
        pcl::PointXYZ(200.0f, 100.0f, static_cast<float>(-kDepthScale * (plane.disparityAt(200, 100) + 0.3))));
  const Eigen::Vector3d n = plane.uvdNormal(kDepthScale);
  s.normals->push_back(normalOf(n));
  s.normals->push_back(normalOf(n.unitOrthogonal()));
  const auto model = makeModel(s);
  pcl::Indices inliers;
  model->selectWithinDistance(coefficientsOf(plane), threshold, inliers);
  EXPECT_EQ(inliers, pcl::Indices{0});
  model->setNormalDistanceWeight(0.0);
  model->selectWithinDistance(coefficientsOf(plane), threshold, inliers);
  EXPECT_EQ(inliers.size(), 2u);
}

TEST(SampleConsensusModelNormalWeightedPlane, RunsUnderPrecompiledRansacMsacAndLmeds)
{
  const Scene s = makeScene();
  const auto check = [&](pcl::SampleConsensus<pcl::PointXYZ>& estimator, const char* name) {
    ASSERT_TRUE(estimator.computeModel()) << name;
    Eigen::VectorXf coefficients;
    estimator.getModelCoefficients(coefficients);
    const auto found = facade::Plane::fromUvdCoefficients(coefficients.cast<double>(), kDepthScale);
    EXPECT_LT(facade::dihedralAngleDeg(found.uvdNormal(kDepthScale), s.plane.uvdNormal(kDepthScale)), 0.5) << name;
    EXPECT_NEAR(found.disparityAt(250, 150), s.plane.disparityAt(250, 150), 0.1) << name;
    pcl::Indices inliers;
    estimator.getInliers(inliers);
    std::size_t true_inliers = 0;
    for (const auto i : inliers)
      true_inliers += static_cast<std::size_t>(i) < s.inliers ? 1 : 0;
    EXPECT_GT(true_inliers, 0.95 * s.inliers) << name;
    EXPECT_LT(inliers.size() - true_inliers, 10u) << name;
  };
  auto model = makeModel(s);
  // Threshold 6σ of the disparity noise: a minimal-sample model is itself a little off the true plane.
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, 0.3);
  check(ransac, "RANSAC");
  pcl::MEstimatorSampleConsensus<pcl::PointXYZ> msac(makeModel(s), 0.3);
  check(msac, "MSAC");
  pcl::LeastMedianSquares<pcl::PointXYZ> lmeds(makeModel(s), 0.3);
  check(lmeds, "LMedS");
}

TEST(SampleConsensusModelNormalWeightedPlane, InliersAreIndicesOfTheInputCloud)
{
  const Scene s = makeScene(2);
  auto model = makeModel(s);
  pcl::Indices subset;  // every other point
  for (pcl::index_t i = 1; i < static_cast<pcl::index_t>(s.cloud->size()); i += 2)
    subset.push_back(i);
  model->setIndices(subset);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, 0.2);
  ASSERT_TRUE(ransac.computeModel());
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  ASSERT_FALSE(inliers.empty());
  for (const auto i : inliers)
    EXPECT_EQ(i % 2, 1) << "inlier " << i << " is not from the subset";
}

// prepareScoring()'s flat copy scores exactly as the clouds read through the indices, NaN normals included, and is
// never read once the indices have changed.
TEST(SampleConsensusModelNormalWeightedPlane, PreparedScoringCountsAsTheIndexedClouds)
{
  Scene s = makeScene(5);
  for (std::size_t i = 0; i < s.normals->size(); i += 7)
    (*s.normals)[i].normal_x = std::numeric_limits<float>::quiet_NaN();
  const auto plain = makeModel(s), prepared = makeModel(s);
  pcl::Indices subset;
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t>(s.cloud->size()); i += 3)
    subset.push_back(i);
  plain->setIndices(subset);
  prepared->setIndices(subset);
  prepared->prepareScoring();
  std::mt19937 rng(9);
  std::normal_distribution<float> jitter(0.0f, 0.01f);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXf model = coefficientsOf(s.plane);
    for (int k = 0; k < 4; ++k)
      model[k] += jitter(rng) * (k == 3 ? 10.0f : 1.0f);
    for (const double threshold : {0.05, 0.2, 1.0})
      EXPECT_EQ(prepared->countWithinDistance(model, threshold), plain->countWithinDistance(model, threshold));
  }
  // New indices: the copy is of the old ones, so the clouds are read again.
  pcl::Indices first_half;
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t>(s.inliers / 2); ++i)
    first_half.push_back(i);
  prepared->setIndices(first_half);
  plain->setIndices(first_half);
  const Eigen::VectorXf truth = coefficientsOf(s.plane);
  EXPECT_EQ(prepared->countWithinDistance(truth, 0.2), plain->countWithinDistance(truth, 0.2));
  EXPECT_GT(plain->countWithinDistance(truth, 0.2), 0u);
}

TEST(SampleConsensusModelNormalWeightedPlane, OptimizeIsDisparityLeastSquares)
{
  const Scene s = makeScene(3);
  const auto model = makeModel(s);
  pcl::Indices inliers;
  for (pcl::index_t i = 0; i < static_cast<pcl::index_t>(s.inliers); ++i)
    inliers.push_back(i);
  // Least squares by hand: A (a, b, c) = D over the inliers.
  Eigen::MatrixXd a(inliers.size(), 3);
  Eigen::VectorXd d(inliers.size());
  for (std::size_t i = 0; i < inliers.size(); ++i) {
    const auto& p = (*s.cloud)[inliers[i]];
    a.row(i) << p.x, p.y, 1.0;
    d[i] = -p.z / kDepthScale;
  }
  const Eigen::Vector3d expected = a.colPivHouseholderQr().solve(d);
  Eigen::VectorXf optimized;
  const Eigen::VectorXf rough = coefficientsOf(facade::Plane(0.049, -0.021, 12.2));
  model->optimizeModelCoefficients(inliers, rough, optimized);
  const auto found = facade::Plane::fromUvdCoefficients(optimized.cast<double>(), kDepthScale);
  EXPECT_NEAR(found.a(), expected[0], 1e-5);
  EXPECT_NEAR(found.b(), expected[1], 1e-5);
  EXPECT_NEAR(found.c(), expected[2], 1e-3);
  EXPECT_NEAR(optimized.head<3>().norm(), 1.0f, 1e-5f);
}

TEST(SampleConsensusModelNormalWeightedPlane, ProjectPointsMovesAlongDisparity)
{
  const Scene s = makeScene(4);
  const auto model = makeModel(s);
  const pcl::Indices inliers = {0, 5, 9};
  Cloud projected;
  model->projectPoints(inliers, coefficientsOf(s.plane), projected, /*copy_data_fields=*/false);
  ASSERT_EQ(projected.size(), 3u);
  for (std::size_t i = 0; i < inliers.size(); ++i) {
    const auto& p = projected[i];
    EXPECT_FLOAT_EQ(p.x, (*s.cloud)[inliers[i]].x);
    EXPECT_FLOAT_EQ(p.y, (*s.cloud)[inliers[i]].y);
    EXPECT_NEAR(-p.z / kDepthScale, s.plane.disparityAt(p.x, p.y), 1e-4);
  }
  model->projectPoints(inliers, coefficientsOf(s.plane), projected, /*copy_data_fields=*/true);
  EXPECT_EQ(projected.size(), s.cloud->size());
  EXPECT_FLOAT_EQ(projected[1].z, (*s.cloud)[1].z);  // untouched
}

TEST(SampleConsensusModelNormalWeightedPlane, VerifiesSamplesAndRejectsDegenerateModels)
{
  const Scene s = makeScene(5);
  const auto model = makeModel(s);
  EXPECT_TRUE(model->doSamplesVerifyModel({0, 1, 2}, coefficientsOf(s.plane), 0.5));
  EXPECT_FALSE(
      model->doSamplesVerifyModel({0, 1, static_cast<pcl::index_t>(s.inliers + 3)}, coefficientsOf(s.plane), 0.5));
  Eigen::VectorXf through_centre(4);
  through_centre << 1.0f, 0.0f, 0.0f, -250.0f;  // u = 250 for every D: no disparity form
  EXPECT_EQ(model->countWithinDistance(through_centre, 1.0), 0u);
  EXPECT_EQ(model->getModelType(), pcl::SACMODEL_NORMAL_PLANE);
}

TEST(SampleConsensusModelNormalWeightedPlane, MissingOrMismatchedNormalsGiveNoInliers)
{
  const Scene s = makeScene(6);
  auto model = std::make_shared<Model>(s.cloud);
  pcl::Indices inliers{1, 2};
  model->selectWithinDistance(coefficientsOf(s.plane), 0.5, inliers);
  EXPECT_TRUE(inliers.empty());
  auto few = std::make_shared<Normals>();
  few->push_back(pcl::Normal(0, 0, 1));
  model->setInputNormals(few);
  EXPECT_EQ(model->countWithinDistance(coefficientsOf(s.plane), 0.5), 0u);
}

}  // namespace
