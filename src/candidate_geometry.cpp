#include "candidate_geometry.h"

#include <algorithm>
#include <cmath>

namespace facade::detail {

double twoPlaneStatistic(const PlaneFit& whole, const PlaneFit& first, const PlaneFit& second)
{
  const double rss_together = whole.residualSumOfSquares();
  const double rss_apart = first.residualSumOfSquares() + second.residualSumOfSquares();
  const double dof = static_cast<double>(whole.count()) - 6.0;
  if (!std::isfinite(rss_together) || !std::isfinite(rss_apart) || dof <= 0.0 || rss_apart <= 0.0)
    return std::numeric_limits<double>::quiet_NaN();
  return ((rss_together - rss_apart) / 3.0) / (rss_apart / dof);
}

double mergeStatistic(const PlaneFit& a, const PlaneFit& b)
{
  PlaneFit both = a;
  both.merge(b);
  return twoPlaneStatistic(both, a, b);
}

StraightCut bestStraightCut(const std::vector<PlaneFit>& columns, const std::vector<PlaneFit>& rows,
                            std::size_t min_size)
{
  StraightCut best;
  std::vector<PlaneFit> suffix;
  for (const bool by_columns : {true, false}) {
    const std::vector<PlaneFit>& lines = by_columns ? columns : rows;
    const int count = static_cast<int>(lines.size());
    suffix.assign(static_cast<std::size_t>(count) + 1, PlaneFit());
    for (int c = count; c-- > 0;) {
      suffix[c] = suffix[c + 1];
      suffix[c].merge(lines[c]);
    }
    PlaneFit prefix;
    for (int c = 0; c + 1 < count; ++c) {
      prefix.merge(lines[c]);
      if (lines[c].count() == 0 || prefix.count() < min_size || suffix[c + 1].count() < min_size)
        continue;
      const double parts = prefix.residualSumOfSquares() + suffix[c + 1].residualSumOfSquares();
      if (parts < best.rss) {
        best.rss = parts, best.first = prefix, best.second = suffix[c + 1];
        best.by_columns = by_columns, best.cut = c;
      }
    }
  }
  return best;
}

void countRowEdges(const int* row, const int* next, int x, int width, std::vector<int>& shared, std::size_t n)
{
  for (; x < width; ++x) {
    if (x + 1 < width)
      countEdge(shared, n, row[x], row[x + 1]);
    if (next)
      countEdge(shared, n, row[x], next[x]);
  }
}

std::vector<int> sharedEdgesScalar(const std::vector<int>& owner, int width, int height, std::size_t n)
{
  std::vector<int> shared(n * n, 0);
  for (int y = 0; y < height; ++y) {
    const int* row = owner.data() + static_cast<std::size_t>(y) * width;
    countRowEdges(row, y + 1 < height ? row + width : nullptr, 0, width, shared, n);
  }
  return shared;
}

PlanePair::PlanePair(const Plane& j, const Plane& k, double stride, int columns, double width_px)
    : b((j.b() - k.b()) * stride), c(j.c() - k.c()), width(width_px)
{
  const double slope = (j.a() - k.a()) * stride;
  inverse_slope = std::abs(slope) * columns > 1e-9 * width_px ? 1.0 / slope : 0.0;
}

RowSpan pairStrip(const PlanePair& pair, double y, int columns)
{
  const double offset = pair.b * y + pair.c;
  if (pair.inverse_slope == 0.0)  // parallel along the row: all of it or nothing
    return std::abs(offset) < pair.width ? RowSpan{0, columns} : RowSpan{};
  double from = (-pair.width - offset) * pair.inverse_slope, to = (pair.width - offset) * pair.inverse_slope;
  if (from > to)
    std::swap(from, to);
  if (to <= 0.0 || from >= columns - 1)  // the strip from < x < to holds no lattice point of the row
    return RowSpan{};
  const int lo = from < 0.0 ? 0 : static_cast<int>(from) + 1;
  const int whole = static_cast<int>(std::min(to, static_cast<double>(columns)));
  const int hi = whole < to ? whole + 1 : whole;
  return lo < hi ? RowSpan{lo, std::min(hi, columns)} : RowSpan{};
}

}  // namespace facade::detail
