#include <cmath>
#include <limits>
#include <random>
#include <string>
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

TEST(PlaneFit, ColumnsEqualPixelByPixel)
{
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  const facade::Plane truth(0.015, -0.02, 30.0);
  facade::PlaneFit by_pixel, by_column;
  for (int u = 10; u < 70; u += 2) {
    facade::PlaneFit::ColumnSums column;
    for (int v = u % 9; v < 50 + u % 4; v += 2) {
      const double d = truth.disparityAt(u, v) + noise(rng);
      by_pixel.add(u, v, d);
      column.add(v, d);
    }
    by_column.addColumn(u, column);
  }
  by_column.addColumn(100, facade::PlaneFit::ColumnSums());  // an empty column adds nothing
  expectSameFit(by_pixel, by_column);
}

TEST(PlaneFit, ResidualSumOfSquaresIsTheFitsResiduals)
{
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0.0, 0.2);
  const facade::Plane truth(-0.01, 0.03, 8.0);
  facade::PlaneFit fit;
  std::vector<double> u, v, d;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) {
      u.push_back(300 + x), v.push_back(200 + y), d.push_back(truth.disparityAt(u.back(), v.back()) + noise(rng));
      fit.add(u.back(), v.back(), d.back());
    }
  facade::Plane plane;
  ASSERT_TRUE(fit.solve(plane));
  double rss = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i)
    rss += (d[i] - plane.disparityAt(u[i], v[i])) * (d[i] - plane.disparityAt(u[i], v[i]));
  EXPECT_NEAR(fit.residualSumOfSquares(), rss, 1e-9 * rss);
  EXPECT_NEAR(rss / static_cast<double>(d.size()), 0.04, 0.01);
  facade::PlaneFit line;  // undetermined: no residual to speak of
  for (int x = 0; x < 10; ++x)
    line.add(x, 3, 1.0);
  EXPECT_EQ(line.residualSumOfSquares(), std::numeric_limits<double>::infinity());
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

/// The plane a band-limited fit settles on: starting from \p start, refit the pixels within \p band_px of the plane
/// until it stops moving (what a candidate's refit does), with the RMS residual of the last fit.
facade::PlaneFit bandLimitedFit(const std::vector<double>& disparity, int width, int height, double band_px,
                                facade::Plane start, facade::Plane& plane)
{
  facade::PlaneFit fit;
  plane = start;
  for (int pass = 0; pass < 200; ++pass) {
    fit = facade::PlaneFit();
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        const double d = disparity[static_cast<std::size_t>(v) * width + u];
        if (std::abs(d - plane.disparityAt(u, v)) < band_px)
          fit.add(u, v, d);
      }
    facade::Plane next;
    if (!fit.solve(next))
      break;
    const bool settled = (next.coefficients() - plane.coefficients()).norm() < 1e-12;
    plane = next;
    if (settled)
      break;
  }
  return fit;
}

TEST(PlaneFit, BandLimitedCovarianceMatchesTheScatterOfBandLimitedFits)
{
  // A plane fitted to the pixels within a band of itself scatters more than the least-squares covariance of those
  // pixels says: their residuals are cut short. With the correction of bandLimitedCovarianceFactor() the squared
  // Mahalanobis distance from the exact plane averages 3 (three parameters); without it, 3 times the factor. At
  // 2σ (a far facade under `default`: 0.5 px against 0.25 px) and at 1.25σ (the paper's threshold).
  for (const double band_sigmas : {2.0, 1.25}) {
    constexpr double kSigma = 0.25;
    constexpr int kWidth = 60, kHeight = 40, kTrials = 300;
    const facade::Plane truth(0.004, -0.001, 2.5);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, kSigma);
    double plain = 0.0, corrected = 0.0, factor_sum = 0.0;
    std::vector<double> disparity(kWidth * kHeight);
    for (int trial = 0; trial < kTrials; ++trial) {
      for (int v = 0; v < kHeight; ++v)
        for (int u = 0; u < kWidth; ++u)
          disparity[static_cast<std::size_t>(v) * kWidth + u] = truth.disparityAt(u, v) + noise(rng);
      facade::Plane plane;
      const facade::PlaneFit fit = bandLimitedFit(disparity, kWidth, kHeight, band_sigmas * kSigma, truth, plane);
      facade::Plane solved;
      Eigen::Matrix3d covariance;
      double rms = 0.0;
      ASSERT_TRUE(fit.solve(solved, covariance, rms));
      const double factor = facade::bandLimitedCovarianceFactor(rms, band_sigmas * kSigma);
      plain += facade::mahalanobisSquared(solved, covariance, truth) / kTrials;
      corrected += facade::mahalanobisSquared(solved, factor * covariance, truth) / kTrials;
      factor_sum += factor / kTrials;
    }
    SCOPED_TRACE("band " + std::to_string(band_sigmas) + " sigma");
    // The expected factor: 1.67 at 2σ, 5.64 at 1.25σ (plane_fit.h); estimated from each fit's own RMS.
    EXPECT_NEAR(factor_sum, band_sigmas == 2.0 ? 1.67 : 5.64, band_sigmas == 2.0 ? 0.1 : 0.6);
    EXPECT_NEAR(corrected, 3.0, 0.5);
    EXPECT_GT(plain, 1.4 * corrected);
  }
}

TEST(PlaneFit, BandLimitedCovarianceFactorLimits)
{
  EXPECT_EQ(facade::bandLimitedCovarianceFactor(0.1, 0.0), 1.0);  // no band
  EXPECT_EQ(facade::bandLimitedCovarianceFactor(0.1, std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_NEAR(facade::bandLimitedCovarianceFactor(0.001, 1.0), 1.0, 1e-12);  // the band cuts nothing off
  // A spread as wide as the band allows: the largest factor, 154, whatever the spread beyond it.
  EXPECT_NEAR(facade::bandLimitedCovarianceFactor(0.6, 1.0), facade::bandLimitedCovarianceFactor(0.9, 1.0), 1e-9);
  EXPECT_NEAR(facade::bandLimitedCovarianceFactor(0.6, 1.0), 154.0, 1.0);
  // Monotone in the spread between.
  double previous = 1.0;
  for (double rms = 0.05; rms < 0.57; rms += 0.01) {
    const double f = facade::bandLimitedCovarianceFactor(rms, 1.0);
    EXPECT_GE(f, previous) << rms;
    previous = f;
  }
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

TEST(PlaneFit, BlockMeansAverageIndependentNoiseOut)
{
  // A point standing for n pixels is n pixels at it.
  facade::PlaneFit weighted, repeated;
  const double points[5][4] = {
      {3, 4, 10.5, 7}, {40, 6, 11.0, 1}, {12, 30, 9.75, 16}, {33, 27, 10.2, 3}, {20, 15, 10, 2}};
  for (const auto& p : points) {
    weighted.addMean(p[0], p[1], p[2], static_cast<std::size_t>(p[3]));
    for (int k = 0; k < static_cast<int>(p[3]); ++k)
      repeated.add(p[0], p[1], p[2]);
  }
  expectSameFit(weighted, repeated);
  // Pixel noise independent from pixel to pixel: the fit of 8 × 8 block means finds the plane, and its residual per
  // pixel is the noise over the block's 8 pixels of side, not the noise.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.4);
  const facade::Plane truth(0.02, -0.01, 20.0);
  facade::PlaneFit pixels, blocks;
  for (int v0 = 0; v0 < 160; v0 += 8)
    for (int u0 = 0; u0 < 240; u0 += 8) {
      double su = 0, sv = 0, sd = 0;
      for (int v = v0; v < v0 + 8; ++v)
        for (int u = u0; u < u0 + 8; ++u) {
          const double d = truth.disparityAt(u, v) + noise(rng);
          pixels.add(u, v, d);
          su += u, sv += v, sd += d;
        }
      blocks.addMean(su / 64.0, sv / 64.0, sd / 64.0, 64);
    }
  EXPECT_EQ(blocks.count(), pixels.count());
  facade::Plane plane;
  ASSERT_TRUE(blocks.solve(plane));
  EXPECT_NEAR(plane.a(), truth.a(), 1e-3);
  EXPECT_NEAR(plane.b(), truth.b(), 1e-3);
  const double n = static_cast<double>(pixels.count());
  EXPECT_NEAR(std::sqrt(pixels.residualSumOfSquares() / n), 0.4, 0.02);
  EXPECT_NEAR(std::sqrt(blocks.residualSumOfSquares() / n), 0.4 / 8.0, 0.005);
}

}  // namespace
