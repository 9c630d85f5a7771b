#pragma once
// The pure pieces of the candidates' split, merge and final fit (private to libfacade; candidate_refit.cpp runs
// them): the F statistic of two planes against one, the best straight cut of a candidate's pixels, the lattice
// edges two supports share, and the strip of a row where two planes come within a width of each other. Each is a
// function of its arguments alone, tested on its own (test_candidate_geometry.cpp).

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

#include "facade/plane.h"
#include "facade/plane_fit.h"

namespace facade::detail {

/// The F statistic of fitting \p whole's pixels, the union of \p first's and \p second's, with two planes instead of
/// one: (ΔRSS / 3) / (RSS_apart / (n - 6)). NaN when either part or the whole cannot be fitted, or the parts fit
/// exactly.
double twoPlaneStatistic(const PlaneFit& whole, const PlaneFit& first, const PlaneFit& second);

/// twoPlaneStatistic of \p a's and \p b's union.
double mergeStatistic(const PlaneFit& a, const PlaneFit& b);

/// The best straight cut of one candidate's pixels: between two lattice columns or between two rows, the one whose
/// two parts (lines [0, cut] and [cut + 1, end)) leave the least residual sum of squares, each part holding at least
/// min_size pixels and the first part ending on a line that holds some.
struct StraightCut
{
  bool by_columns = true;
  int cut = -1;  ///< the first part is lines [0, cut]; -1: no cut has two parts of min_size
  PlaneFit first, second;
  double rss = std::numeric_limits<double>::infinity();  ///< of the two parts' fits

  bool found() const { return cut >= 0; }
};

/// The best cut given the fits of the candidate's pixels in each lattice column (\p columns) and row (\p rows).
/// Ties go to the columns, then to the lowest cut.
StraightCut bestStraightCut(const std::vector<PlaneFit>& columns, const std::vector<PlaneFit>& rows,
                            std::size_t min_size);

/// For each pair of candidates a < b, the 4-neighbour lattice edges between a point of a and a point of b on the
/// W×H \p owner map (candidate of each point, -1: none): shared[a·n + b], size n·n, zero elsewhere. The SSE2
/// kernel (candidate_kernels.cpp) skips groups of points whose right and lower neighbours have their owner (a
/// support's inside); its result is the scalar count's.
std::vector<int> sharedEdges(const std::vector<int>& owner, int width, int height, std::size_t n);
/// The same without SSE2: the reference the kernel is tested against.
std::vector<int> sharedEdgesScalar(const std::vector<int>& owner, int width, int height, std::size_t n);
/// Counts the edge between a point of candidate \p a and one of \p b in \p shared (n·n, at min·n + max); nothing
/// when either is -1 (no candidate) or both are one candidate.
inline void countEdge(std::vector<int>& shared, std::size_t n, int a, int b)
{
  if (a >= 0 && b >= 0 && b != a)
    ++shared[static_cast<std::size_t>(std::min(a, b)) * n + static_cast<std::size_t>(std::max(a, b))];
}
/// Adds to \p shared the edges of the points [x, width) of \p row: to the right, and down to \p next (null on the
/// last row).
void countRowEdges(const int* row, const int* next, int x, int width, std::vector<int>& shared, std::size_t n);

/// How two planes j and k differ along the rows of a lattice of \p stride pixels and \p columns points per row:
/// (j - k)(x, y) = slope·x + b·y + c in lattice coordinates, and the half-width of their strip.
struct PlanePair
{
  double b = 0.0, c = 0.0;
  double inverse_slope = 0.0;  ///< 1 / slope; 0: the planes are parallel along the rows
  double width = 0.0;

  PlanePair() = default;
  PlanePair(const Plane& j, const Plane& k, double stride, int columns, double width);
};

/// The lattice points x of row \p y (0 ≤ x < columns) where the two planes of \p pair are less than its width
/// apart, as [lo, hi); lo == hi when there are none. Parallel planes give the whole row or nothing.
struct RowSpan
{
  int lo = 0, hi = 0;
};
RowSpan pairStrip(const PlanePair& pair, double y, int columns);

}  // namespace facade::detail
