#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "facade/plane_fit.h"

namespace {

/// Two fits of the same pixels, gathered two ways, solve alike (the RSS is a difference of large sums: 1e-9).
void expectSameFit(const facade::PlaneFit& x, const facade::PlaneFit& y)
{
  facade::Plane a, b;
  Eigen::Matrix3d ca, cb;
  double ra = 0.0, rb = 0.0;
  ASSERT_TRUE(x.solve(a, ca, ra));
  ASSERT_TRUE(y.solve(b, cb, rb));
  EXPECT_EQ(x.count(), y.count());
  EXPECT_NEAR(a.a(), b.a(), 1e-12);
  EXPECT_NEAR(a.b(), b.b(), 1e-12);
  EXPECT_NEAR(a.c(), b.c(), 1e-9);
  EXPECT_NEAR(ra, rb, 1e-9);
  EXPECT_LT((ca - cb).norm(), 1e-12);
}

TEST(PlaneFit, RecoversAnExactPlane)
{
  const facade::Plane truth(0.013, -0.004, 21.5);
  facade::PlaneFit fit;
  for (int v = 100; v < 140; ++v)
    for (int u = 300; u < 360; ++u)
      fit.add(u, v, truth.disparityAt(u, v));
  facade::Plane plane;
  Eigen::Matrix3d covariance;
  double rms = -1.0;
  ASSERT_TRUE(fit.solve(plane, covariance, rms));
  EXPECT_NEAR(plane.a(), truth.a(), 1e-10);
  EXPECT_NEAR(plane.b(), truth.b(), 1e-10);
  EXPECT_NEAR(plane.c(), truth.c(), 1e-8);
  EXPECT_NEAR(rms, 0.0, 1e-6);
  EXPECT_EQ(fit.count(), 40u * 60u);
}

TEST(PlaneFit, RunsEqualPixelByPixel)
{
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  const facade::Plane truth(-0.02, 0.01, 12.0);
  facade::PlaneFit by_pixel, by_run;
  const int step = 2;
  for (int y = 0; y < 30; ++y) {
    const int x0 = y % 7, x1 = 40 + y % 5;
    std::vector<float> d;
    for (int x = x0; x < x1; ++x) {
      d.push_back(static_cast<float>(truth.disparityAt(step * x, step * y)) + noise(rng));
      by_pixel.add(step * x, step * y, d.back());
    }
    by_run.addRun(x0, x1, step, step * y, d.data());
  }
  expectSameFit(by_pixel, by_run);
}

TEST(PlaneFit, CovarianceMatchesTheScatterOfRepeatedFits)
{
  // The reported standard deviation of c' agrees with the spread of c' over independent noisy fits.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.2);
  const facade::Plane truth(0.01, 0.0, 30.0);
  std::vector<double> offsets;
  double reported = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    facade::PlaneFit fit;
    for (int v = 0; v < 20; ++v)
      for (int u = 0; u < 20; ++u)
        fit.add(u, v, truth.disparityAt(u, v) + noise(rng));
    facade::Plane plane;
    Eigen::Matrix3d covariance;
    double rms = 0.0;
    ASSERT_TRUE(fit.solve(plane, covariance, rms));
    offsets.push_back(plane.c());
    reported += std::sqrt(covariance(2, 2)) / 200.0;
  }
  double mean = 0.0, var = 0.0;
  for (const double c : offsets)
    mean += c / offsets.size();
  for (const double c : offsets)
    var += (c - mean) * (c - mean) / (offsets.size() - 1);
  EXPECT_NEAR(std::sqrt(var) / reported, 1.0, 0.15);
}

TEST(PlaneFit, RefusesDegeneratePixels)
{
  facade::Plane plane(1, 2, 3);
  facade::PlaneFit few;
  for (int i = 0; i < 3; ++i)
    few.add(i, i * i, 5.0);
  EXPECT_FALSE(few.solve(plane));
  facade::PlaneFit line;  // one image row: b' is undetermined
  for (int u = 0; u < 50; ++u)
    line.add(u, 7, 10.0 + 0.1 * u);
  EXPECT_FALSE(line.solve(plane));
  EXPECT_DOUBLE_EQ(plane.a(), 1.0);  // outputs untouched
}

TEST(PlaneFit, MergeIsTheFitOfTheUnion)
{
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0.0, 0.1);
  const facade::Plane truth(0.03, -0.01, 15.0);
  facade::PlaneFit left, right, all;
  for (int v = 0; v < 30; ++v)
    for (int u = 0; u < 60; ++u) {
      const double d = truth.disparityAt(u, v) + noise(rng);
      (u < 25 ? left : right).add(u, v, d);
      all.add(u, v, d);
    }
  left.merge(right);
  expectSameFit(left, all);
}

}  // namespace
