#include "candidate_support.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "candidate_kernels.h"
#include "cpu_dispatch.h"
#include "facade/uvd_cloud.h"

namespace facade::detail {

namespace {

// A region of a candidate's support smaller than this share of its largest region is not part of it.
constexpr double kMinRegionShare = 0.5;

}  // namespace

/// The lattice of \p cloud into \p lattice (its memory stays when the frame's size does).
void makeLattice(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale, int window_px, Lattice& lattice)
{
  disparityFromUvdCloud(cloud, depth_scale, lattice.disparity);
  lattice.stride = 1;
  lattice.frame_width = lattice.disparity.cols;
  if (window_px < 3) {
    lattice.local_mean.release();
    return;
  }
  // Running window sums: column sums over the window's rows, updated row by row, then a sliding sum along the row.
  // Doubles, so that adding and removing rows leaves no drift.
  const int rows = lattice.disparity.rows, cols = lattice.disparity.cols, half = window_px / 2;
  const double min_count = 0.5 * window_px * window_px;
  std::vector<double> column_sum(cols, 0.0), column_count(cols, 0.0), window_sum(cols), window_count(cols);
  const auto addRow = [&](int y, double sign) {
    const float* d = lattice.disparity.ptr<float>(y);
    int x = 0;
#if defined(__SSE2__)
    // Two columns at a time; an invalid pixel adds +0.0, which leaves the sums as they were (they are never -0.0).
    const __m128d signs = _mm_set1_pd(sign), largest = _mm_set1_pd(std::numeric_limits<float>::max());
    const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
    for (; x + 2 <= cols; x += 2) {
      const __m128d two = _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(d + x))));
      const __m128d finite = _mm_cmple_pd(_mm_and_pd(two, magnitude), largest);
      _mm_storeu_pd(&column_sum[x],
                    _mm_add_pd(_mm_loadu_pd(&column_sum[x]), _mm_and_pd(finite, _mm_mul_pd(signs, two))));
      _mm_storeu_pd(&column_count[x], _mm_add_pd(_mm_loadu_pd(&column_count[x]), _mm_and_pd(finite, signs)));
    }
#endif
    for (; x < cols; ++x)
      if (std::isfinite(d[x])) {
        column_sum[x] += sign * d[x];
        column_count[x] += sign;
      }
  };
  for (int y = 0; y < std::min(half, rows); ++y)
    addRow(y, 1.0);
  lattice.local_mean.create(lattice.disparity.size(), CV_32FC1);
  for (int y = 0; y < rows; ++y) {
    if (y + half < rows)
      addRow(y + half, 1.0);
    if (y - half - 1 >= 0)
      addRow(y - half - 1, -1.0);
    float* mean = lattice.local_mean.ptr<float>(y);
    double sum = 0.0, count = 0.0;
    for (int x = 0; x < std::min(half, cols); ++x)
      sum += column_sum[x], count += column_count[x];
    // The window slides along the row: in at x + half, out at x - half - 1, in that order, as far as they exist.
    const auto slide = [&](int x, bool in, bool out) {
      if (in)
        sum += column_sum[x + half], count += column_count[x + half];
      if (out)
        sum -= column_sum[x - half - 1], count -= column_count[x - half - 1];
      window_sum[x] = sum, window_count[x] = count;
    };
    const int enter_end = cols - half, leave_begin = std::min(half + 1, cols);
    int x = 0;
    for (; x < std::min(leave_begin, enter_end); ++x)
      slide(x, true, false);
    for (; x < enter_end; ++x)
      slide(x, true, true);
    for (; x < cols; ++x)
      slide(x, x + half < cols, x - half - 1 >= 0);
    // The means, where enough of the window is valid; the divisions two at a time where SSE2 is there (they are
    // most of the time this takes, and no sum waits for them).
    x = 0;
#if defined(__SSE2__)
    const __m128d enough = _mm_set1_pd(min_count), nan = _mm_set1_pd(std::numeric_limits<double>::quiet_NaN());
    for (; x + 2 <= cols; x += 2) {
      const __m128d counts = _mm_loadu_pd(&window_count[x]);
      const __m128d quotient = _mm_div_pd(_mm_loadu_pd(&window_sum[x]), counts);
      const __m128d valid = _mm_cmpge_pd(counts, enough);
      const __m128 two = _mm_cvtpd_ps(_mm_or_pd(_mm_and_pd(valid, quotient), _mm_andnot_pd(valid, nan)));
      _mm_storel_pi(reinterpret_cast<__m64*>(mean + x), two);
    }
#endif
    for (; x < cols; ++x)
      mean[x] = window_count[x] >= min_count ? static_cast<float>(window_sum[x] / window_count[x])
                                             : std::numeric_limits<float>::quiet_NaN();
  }
}

/// A valid pixel joins the first candidate in \p order whose raw disparity residual is below \p threshold_px and
/// whose local-mean residual is below that candidate's \p gate_px (when the lattice has local means). A pixel goes
/// to one candidate only, and by priority rather than to the nearest plane: two candidates close to the same facade
/// would otherwise split its pixels by the sign of their noise and bias both. The exception is the two halves of a
/// split candidate (\p sibling: the other half of each plane, -1 for none), two surfaces known to differ: a pixel
/// both accept goes to the one nearer its local mean, or the first half would take back what the second explains
/// better. Fills the owner of each pixel (-1: none) and its local-mean residual in \p buffers.
void assignOwners(const Lattice& lattice, const std::vector<Plane>& planes, double threshold_px,
                  const std::vector<double>& gate_px, const std::vector<std::size_t>& order,
                  const std::vector<int>& sibling, PassBuffers& buffers)
{
  const bool gated = !lattice.local_mean.empty();
  const int width = lattice.disparity.cols;
  // Every element of both is written below.
  buffers.owner.resize(lattice.disparity.total());
  buffers.residual.resize(lattice.disparity.total());
  // The planes in priority order, as flat float arrays: the inner loop runs for every valid pixel.
  const std::size_t n = order.size();
  RowPlanes row_planes;
  row_planes.slope_u.assign(n, 0.0f);
  row_planes.row_offset.assign(n, 0.0f);
  row_planes.gate.assign(n, -1.0f);
  row_planes.candidate.assign(order.begin(), order.end());
  std::vector<float> slope_v(n), offset(n);
  // The order position of the other half of candidate k is sibling_at[k + 1] (-1: none, and at 0, for no owner).
  std::vector<int> position(planes.size(), -1), sibling_at(planes.size() + 1, -1);
  for (std::size_t j = 0; j < n; ++j)
    position[order[j]] = static_cast<int>(j);
  for (std::size_t k = 0; k < planes.size(); ++k)
    if (sibling[k] >= 0)
      sibling_at[k + 1] = position[static_cast<std::size_t>(sibling[k])];
  const bool any_sibling = std::any_of(sibling_at.begin(), sibling_at.end(), [](int j) { return j >= 0; });
  for (std::size_t j = 0; j < n; ++j) {
    const Plane& plane = planes[order[j]];
    row_planes.slope_u[j] = static_cast<float>(plane.a() * lattice.stride);
    slope_v[j] = static_cast<float>(plane.b() * lattice.stride);
    offset[j] = static_cast<float>(plane.c());
    row_planes.gate[j] = gated ? static_cast<float>(gate_px[order[j]]) : std::numeric_limits<float>::infinity();
  }
  const auto threshold = static_cast<float>(threshold_px);
  const auto& slope_u = row_planes.slope_u;
  const auto& row_offset = row_planes.row_offset;
  const auto& gate = row_planes.gate;
  const bool avx2 = detail::avx2Enabled();
  for (int y = 0; y < lattice.disparity.rows; ++y) {
    for (std::size_t j = 0; j < n; ++j)
      row_planes.row_offset[j] = slope_v[j] * static_cast<float>(y) + offset[j];
    const float* row = lattice.disparity.ptr<float>(y);
    const float* mean_row = gated ? lattice.local_mean.ptr<float>(y) : row;
    int* owner_row = buffers.owner.data() + static_cast<std::size_t>(y) * width;
    float* residual_row = buffers.residual.data() + static_cast<std::size_t>(y) * width;
    // Groups of 8 columns with AVX2, then of 4 with SSE2, then one at a time.
    int x = 0;
#if FACADE_HAVE_AVX2_KERNELS
    if (avx2)
      x = firstAcceptingAvx2(row_planes, x, width, row, mean_row, threshold, owner_row, residual_row);
#endif
#if defined(__SSE2__)
    x = firstAcceptingSse2(row_planes, x, width, row, mean_row, threshold, owner_row, residual_row);
#endif
    for (; x < width; ++x) {
      const auto fx = static_cast<float>(x);
      const int j = std::isfinite(row[x]) && std::isfinite(mean_row[x])
                        ? row_planes.firstAccepting(fx, row[x], mean_row[x], threshold)
                        : -1;
      owner_row[x] = j < 0 ? -1 : row_planes.candidate[static_cast<std::size_t>(j)];
      residual_row[x] = j < 0 ? 0.0f : mean_row[x] - (slope_u[j] * fx + row_offset[j]);
    }
    // Split halves: a pixel both accept goes to the one whose plane is nearer its local mean.
    if (any_sibling)
      for (int i = 0; i < width; ++i) {
        const int other = sibling_at[static_cast<std::size_t>(owner_row[i] + 1)];
        if (other < 0)
          continue;
        const auto fx = static_cast<float>(i);
        const float at_other = slope_u[other] * fx + row_offset[other];
        const float other_residual = mean_row[i] - at_other;
        if (std::abs(at_other - row[i]) < threshold && std::abs(other_residual) < gate[other] &&
            std::abs(other_residual) < std::abs(residual_row[i])) {
          owner_row[i] = row_planes.candidate[static_cast<std::size_t>(other)];
          residual_row[i] = other_residual;
        }
      }
    if (!gated)
      std::fill(residual_row, residual_row + width, 0.0f);
  }
}

/// Calls \p run(x0, x1, k) for each run [x0, x1) of equal owners k of \p row (of \p width), left to right. The
/// columns where the owner changes are found four at a time where SSE2 is there, as a bit mask per 64 columns, and
/// the runs read off it: a row holds a few long runs of facade and many short ones of clutter, and ending a scan
/// run by run mispredicts once per run.
template <typename Run>
void forEachRun(const int* row, int width, Run run)
{
  int start = 0;
  for (int base = 0; base < width; base += 64) {
    const int end = std::min(base + 64, width);
    std::uint64_t change = 0;  // bit i: the owner of column base + i differs from its left neighbour's
    int x = std::max(base, 1);
#if defined(__SSE2__)
    for (; x + 4 <= end; x += 4) {
      const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
      const __m128i left = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x - 1));
      const auto equal = static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(here, left))));
      change |= static_cast<std::uint64_t>(~equal & 0xFu) << (x - base);
    }
#endif
    for (; x < end; ++x)
      change |= static_cast<std::uint64_t>(row[x] != row[x - 1]) << (x - base);
    for (; change != 0; change &= change - 1) {
      const int boundary = base + __builtin_ctzll(change);
      run(start, boundary, row[start]);
      start = boundary;
    }
  }
  run(start, width, row[start]);
}

/// Keeps, for each candidate, the 4-connected regions of its pixels that hold at least kMinRegionShare of its
/// largest region. A facade is one surface, cut at most into a few large pieces by what stands in front of it;
/// clutter that happens to cross the extended plane elsewhere in the image (a tree crown beside the building)
/// forms a separate, smaller region.
void keepMainRegions(PassBuffers& buffers, int width, std::size_t plane_count)
{
  // Connected components on runs: each row's runs of one owner, joined by a union-find to the runs of the same
  // owner they touch in the row above. A facade row is a few runs, so this touches each pixel once, to find them.
  auto& owner = buffers.owner;
  auto& runs = buffers.runs;
  auto& row_begin = buffers.row_begin;
  auto& parent = buffers.parent;
  runs.clear();
  row_begin.clear();
  parent.clear();
  const auto find = [&](int r) {
    while (parent[r] != r)
      r = parent[r] = parent[parent[r]];
    return r;
  };
  const std::size_t w = static_cast<std::size_t>(width);
  const std::size_t rows = owner.size() / w;
  for (std::size_t y = 0; y < rows; ++y) {
    row_begin.push_back(runs.size());
    forEachRun(owner.data() + y * w, width, [&](int x0, int x1, int k) {
      if (k >= 0) {
        runs.push_back({x0, x1, k});
        parent.push_back(static_cast<int>(parent.size()));
      }
    });
    if (y == 0)
      continue;
    // Runs of the row above that overlap in x and have the same owner are one region (4-connectivity).
    std::size_t above = row_begin[y - 1];
    const std::size_t above_end = row_begin[y];
    for (std::size_t r = above_end; r < runs.size(); ++r) {
      while (above < above_end && runs[above].x1 <= runs[r].x0)
        ++above;
      for (std::size_t q = above; q < above_end && runs[q].x0 < runs[r].x1; ++q) {
        if (runs[q].owner != runs[r].owner)
          continue;
        const int a = find(static_cast<int>(q)), b = find(static_cast<int>(r));
        if (a != b)
          parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  row_begin.push_back(runs.size());
  auto& region_size = buffers.region_size;
  region_size.assign(runs.size(), 0);
  // Each run's parent becomes its root: a root run comes before the other runs of its region.
  for (std::size_t r = 0; r < runs.size(); ++r) {
    parent[r] = parent[static_cast<std::size_t>(parent[r])];
    region_size[static_cast<std::size_t>(parent[r])] += runs[r].x1 - runs[r].x0;
  }
  std::vector<int> largest(plane_count, 0);
  for (std::size_t r = 0; r < runs.size(); ++r)
    largest[runs[r].owner] = std::max(largest[runs[r].owner], region_size[r]);
  for (std::size_t y = 0; y + 1 < row_begin.size(); ++y)
    for (std::size_t r = row_begin[y]; r < row_begin[y + 1]; ++r)
      if (region_size[static_cast<std::size_t>(parent[r])] < kMinRegionShare * largest[runs[r].owner]) {
        std::fill(owner.begin() + static_cast<std::ptrdiff_t>(y * w + runs[r].x0),
                  owner.begin() + static_cast<std::ptrdiff_t>(y * w + runs[r].x1), -1);
        runs[r].owner = -1;
      }
}

/// Appends to \p out the frame lattice indices of the points [x0, x1) of a lattice row that starts at frame index
/// \p frame_row, \p stride pixels apart.
void appendRun(pcl::Indices& out, pcl::index_t frame_row, int stride, int x0, int x1)
{
  if (x1 <= x0)
    return;
  const std::size_t at = out.size();
  out.resize(at + static_cast<std::size_t>(x1 - x0));
  pcl::index_t* next = out.data() + at;
  for (pcl::index_t i = frame_row + stride * x0, end = frame_row + stride * x1; i < end; i += stride)
    *next++ = i;
}

/// One pass over the lattice: owners, main regions, then a least-squares fit of the raw disparities per plane.
/// Fills the pixels of each plane in \p support and its local-mean residuals into \p gates when asked.
std::vector<PlaneFit> fitSupport(const Lattice& lattice, const std::vector<Plane>& planes, double threshold_px,
                                 const std::vector<double>& gate_px, const std::vector<std::size_t>& order,
                                 const std::vector<int>& sibling, PassBuffers& buffers,
                                 std::vector<pcl::Indices>* support, std::vector<GateEstimate>* gates)
{
  assignOwners(lattice, planes, threshold_px, gate_px, order, sibling, buffers);
  const int width = lattice.disparity.cols;
  keepMainRegions(buffers, width, planes.size());
  std::vector<PlaneFit> fits(planes.size());
  if (support) {
    support->resize(planes.size());
    for (auto& pixels : *support)
      pixels.clear();
  }
  if (gates) {
    gates->resize(planes.size(), GateEstimate(threshold_px));
    for (auto& gate : *gates)
      gate.reset(threshold_px);
  }
  const auto stride = static_cast<double>(lattice.stride);
  for (int y = 0; y < lattice.disparity.rows; ++y) {
    const float* d = lattice.disparity.ptr<float>(y);
    const float* residual = buffers.residual.data() + static_cast<std::size_t>(y) * width;
    const pcl::index_t frame_row = static_cast<pcl::index_t>(lattice.stride * y) * lattice.frame_width;
    for (std::size_t r = buffers.row_begin[y]; r < buffers.row_begin[y + 1]; ++r) {
      const auto& run = buffers.runs[r];
      if (run.owner < 0)
        continue;
      fits[run.owner].addRun(run.x0, run.x1, stride, stride * y, d + run.x0);
      if (support)
        appendRun((*support)[run.owner], frame_row, lattice.stride, run.x0, run.x1);
      if (gates)
        (*gates)[run.owner].add(residual + run.x0, run.x1 - run.x0);
    }
  }
  return fits;
}

}  // namespace facade::detail
