// The pure pieces of the candidates' split, merge and final fit (private header src/candidate_geometry.h), each
// against a brute-force reference on random inputs.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../src/candidate_geometry.h"

namespace {

using facade::Plane;
using facade::PlaneFit;
using facade::detail::bestStraightCut;
using facade::detail::pairStrip;
using facade::detail::PlanePair;
using facade::detail::RowSpan;

/// A W×H lattice of disparities (NaN: no pixel of the candidate) from \p left on columns < boundary (rows when
/// !by_columns) and \p right beyond, with Gaussian noise and a share of holes.
std::vector<double> twoPlaneLattice(std::mt19937& rng, int width, int height, const Plane& left, const Plane& right,
                                    bool by_columns, int boundary, double noise, double holes)
{
  std::normal_distribution<double> gauss(0.0, noise);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> d(static_cast<std::size_t>(width) * height, std::nan(""));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      if (unit(rng) < holes)
        continue;
      const Plane& plane = (by_columns ? x : y) < boundary ? left : right;
      d[static_cast<std::size_t>(y) * width + x] = plane.disparityAt(x, y) + gauss(rng);
    }
  return d;
}

/// The fit of the lattice points with \p first_part(x, y), from scratch.
template <class Part>
PlaneFit fitWhere(const std::vector<double>& d, int width, int height, Part&& first_part)
{
  PlaneFit fit;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double value = d[static_cast<std::size_t>(y) * width + x];
      if (std::isfinite(value) && first_part(x, y))
        fit.add(x, y, value);
    }
  return fit;
}

TEST(CandidateGeometry, TwoPlaneStatisticSeparatesTwoPlanesFromOne)
{
  std::mt19937 rng(5);
  const Plane a(0.02, 0.01, 20.0), b(-0.08, 0.02, 24.0);
  for (int trial = 0; trial < 10; ++trial) {
    const auto one = twoPlaneLattice(rng, 30, 20, a, a, true, 15, 0.1, 0.1);
    const auto two = twoPlaneLattice(rng, 30, 20, a, b, true, 15, 0.1, 0.1);
    const auto left = [](int x, int) { return x < 15; };
    const auto right = [](int x, int) { return x >= 15; };
    const auto all = [](int, int) { return true; };
    const double f_one = facade::detail::twoPlaneStatistic(fitWhere(one, 30, 20, all), fitWhere(one, 30, 20, left),
                                                           fitWhere(one, 30, 20, right));
    const double f_two = facade::detail::twoPlaneStatistic(fitWhere(two, 30, 20, all), fitWhere(two, 30, 20, left),
                                                           fitWhere(two, 30, 20, right));
    EXPECT_LT(f_one, 10.0) << trial;  // F(3, n - 6): below 10 but for one chance in thousands
    EXPECT_GT(f_two, 1000.0) << trial;
    EXPECT_NEAR(facade::detail::mergeStatistic(fitWhere(two, 30, 20, left), fitWhere(two, 30, 20, right)), f_two,
                1e-9 * f_two);
  }
  // Parts too small to fit give NaN (never split, never merged).
  PlaneFit tiny;
  tiny.add(0, 0, 1.0);
  EXPECT_TRUE(std::isnan(facade::detail::twoPlaneStatistic(tiny, tiny, tiny)));
}

TEST(CandidateGeometry, TheBestStraightCutIsTheBruteForceOne)
{
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> size(6, 16);
  std::uniform_real_distribution<double> coefficient(-0.2, 0.2);
  int found = 0, at_boundary = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int width = size(rng), height = size(rng);
    const bool by_columns = trial % 2 == 0;
    const int lines = by_columns ? width : height;
    const int boundary = std::uniform_int_distribution<int>(1, lines - 1)(rng);
    const Plane left(coefficient(rng), coefficient(rng), 20.0);
    const Plane right = trial % 5 == 0 ? left : Plane(coefficient(rng), coefficient(rng), 22.0);
    const auto d = twoPlaneLattice(rng, width, height, left, right, by_columns, boundary, 0.05, 0.2);
    const std::size_t min_size = static_cast<std::size_t>(std::uniform_int_distribution<int>(3, 20)(rng));

    std::vector<PlaneFit> columns(static_cast<std::size_t>(width)), rows(static_cast<std::size_t>(height));
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        if (const double value = d[static_cast<std::size_t>(y) * width + x]; std::isfinite(value)) {
          columns[x].add(x, y, value);
          rows[y].add(x, y, value);
        }
    const auto cut = bestStraightCut(columns, rows, min_size);

    // Every cut, fitted from scratch: the first part ends on a line holding points, both parts hold min_size.
    double best = std::numeric_limits<double>::infinity();
    bool best_columns = true;
    int best_cut = -1;
    for (const bool columns_first : {true, false})
      for (int c = 0; c + 1 < (columns_first ? width : height); ++c) {
        const auto first = fitWhere(d, width, height, [&](int x, int y) { return (columns_first ? x : y) <= c; });
        const auto second = fitWhere(d, width, height, [&](int x, int y) { return (columns_first ? x : y) > c; });
        const auto line = fitWhere(d, width, height, [&](int x, int y) { return (columns_first ? x : y) == c; });
        if (line.count() == 0 || first.count() < min_size || second.count() < min_size)
          continue;
        const double rss = first.residualSumOfSquares() + second.residualSumOfSquares();
        // Sums merged line by line and added point by point round differently: a near tie may go either way.
        if (rss < best * (1.0 - 1e-9)) {
          best = rss, best_columns = columns_first, best_cut = c;
        }
      }
    ASSERT_EQ(cut.found(), best_cut >= 0) << trial;
    if (!cut.found())
      continue;
    ++found;
    EXPECT_NEAR(cut.rss, best, 1e-6 * std::max(1.0, best)) << trial;
    EXPECT_EQ(cut.first.count() + cut.second.count(),
              fitWhere(d, width, height, [](int, int) { return true; }).count());
    EXPECT_GE(cut.first.count(), min_size);
    EXPECT_GE(cut.second.count(), min_size);
    if (std::abs(cut.rss - best) < 1e-9 * std::max(1.0, best)) {
      EXPECT_EQ(cut.by_columns, best_columns) << trial;
      EXPECT_EQ(cut.cut, best_cut) << trial;
    }
    // Two planes 2 px apart: the cut lies on their boundary.
    if (trial % 5 != 0 && cut.by_columns == by_columns && cut.cut == boundary - 1)
      ++at_boundary;
  }
  EXPECT_GT(found, 150);
  EXPECT_GT(at_boundary, 100);
}

/// Every 4-neighbour edge, counted the plain way.
std::vector<int> bruteForceEdges(const std::vector<int>& owner, int width, int height, std::size_t n)
{
  std::vector<int> shared(n * n, 0);
  const auto at = [&](int x, int y) { return owner[static_cast<std::size_t>(y) * width + x]; };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, {0, 1}}) {
        if (x + dx >= width || y + dy >= height)
          continue;
        const int a = at(x, y), b = at(x + dx, y + dy);
        if (a >= 0 && b >= 0 && a != b)
          ++shared[static_cast<std::size_t>(std::min(a, b)) * n + static_cast<std::size_t>(std::max(a, b))];
      }
  return shared;
}

TEST(CandidateGeometry, SharedEdgesCountEachBoundaryOnce)
{
  std::mt19937 rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    const int width = std::uniform_int_distribution<int>(1, 23)(rng);
    const int height = std::uniform_int_distribution<int>(1, 9)(rng);
    const std::size_t n = static_cast<std::size_t>(std::uniform_int_distribution<int>(1, 5)(rng));
    // Blocks of one owner (supports' insides, which the kernel skips) with scattered others.
    std::vector<int> owner(static_cast<std::size_t>(width) * height);
    const int block = std::uniform_int_distribution<int>(1, 6)(rng);
    std::uniform_int_distribution<int> label(-1, static_cast<int>(n) - 1);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        owner[static_cast<std::size_t>(y) * width + x] =
            unit(rng) < 0.15 ? label(rng)
                             : static_cast<int>(((x / block) + (y / block)) % (static_cast<int>(n) + 1)) - 1;
    const auto expected = bruteForceEdges(owner, width, height, n);
    EXPECT_EQ(facade::detail::sharedEdgesScalar(owner, width, height, n), expected) << trial;
    EXPECT_EQ(facade::detail::sharedEdges(owner, width, height, n), expected) << trial;
  }
}

TEST(CandidateGeometry, APairsStripHoldsTheRowPointsWhereThePlanesComeClose)
{
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> slope(-0.05, 0.05);
  int inside_total = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double stride = trial % 2 == 0 ? 1.0 : 2.0;
    const int columns = std::uniform_int_distribution<int>(2, 300)(rng);
    const Plane j(slope(rng), slope(rng), 20.0 + slope(rng) * 40.0);
    // Some pairs parallel along the rows (equal a'), which the strip takes whole or not at all.
    const Plane k(trial % 7 == 0 ? j.a() : slope(rng), slope(rng), 20.0 + slope(rng) * 40.0);
    const double width = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    const PlanePair pair(j, k, stride, columns, width);
    for (int y = 0; y < 60; y += 7) {
      const RowSpan span = pairStrip(pair, y, columns);
      ASSERT_LE(span.lo, span.hi);
      ASSERT_GE(span.lo, 0);
      ASSERT_LE(span.hi, columns);
      for (int x = 0; x < columns; ++x) {
        const double apart = j.disparityAt(stride * x, stride * y) - k.disparityAt(stride * x, stride * y);
        if (std::abs(std::abs(apart) - width) < 1e-9)
          continue;  // on the strip's edge: rounding decides
        const bool inside = std::abs(apart) < width;
        inside_total += inside;
        EXPECT_EQ(x >= span.lo && x < span.hi, inside)
            << "trial " << trial << " row " << y << " x " << x << " apart " << apart << " width " << width;
      }
    }
  }
  EXPECT_GT(inside_total, 1000);
}

}  // namespace
