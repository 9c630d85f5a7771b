#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <vector>

#include "facade/errors.h"
#include "facade/facade_segmenter.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"

namespace facade {

namespace {

/// More planes against fewer over a facade's block means: the RMS the fewer leave over the more, in units of what the
/// more leave (floored at 1e-12 of the pixels, for pieces fitted exactly), taken when it is at least min_ratio and
/// its F statistic, ratio² (blocks - 3 planes) / 3 for \p planes planes, at least min_f (a small facade's few blocks
/// split well by chance). A degenerate fit (an infinite RSS) counts as a ratio of 0.
struct SplitTest
{
  double ratio = 0.0;
  bool passes = false;
};
SplitTest splitTest(double rss_fewer, double rss_more, double pixels, int blocks, int planes, double min_ratio,
                    double min_f)
{
  SplitTest test;
  if (std::isfinite(rss_fewer) && std::isfinite(rss_more))
    test.ratio = std::sqrt(std::max(0.0, rss_fewer - rss_more) / std::max(rss_more, 1e-12 * pixels));
  const double f_statistic = test.ratio * test.ratio * (blocks - 3.0 * planes) / 3.0;
  test.passes = test.ratio >= min_ratio && f_statistic >= min_f;
  return test;
}

/// A piece spans at least this many non-empty block columns: a narrower one is the blocks a crease runs through,
/// mixed and fitted by a plane of neither wall.
constexpr int kMinPieceColumns = 3;

/// The labels of one facade's pieces while it is split: its own and the new ones [first_new, last_new].
struct Members
{
  std::uint16_t id = 0, first_new = 1, last_new = 0;
  bool operator()(std::uint16_t label) const { return label == id || (label >= first_new && label <= last_new); }
};

struct Box
{
  int u0 = std::numeric_limits<int>::max(), v0 = std::numeric_limits<int>::max(), u1 = -1, v1 = -1;  // inclusive
  bool empty() const { return u1 < u0; }
  void add(int u, int v) { u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v); }
  void add(const Box& b)
  {
    u0 = std::min(u0, b.u0), u1 = std::max(u1, b.u1), v0 = std::min(v0, b.v0), v1 = std::max(v1, b.v1);
  }
};

/// The block means of facade \p id's pixels with a valid disparity within band_px of \p plane, one fit per block
/// column of the frame (column x holds the blocks whose left edge is x·block_px). A block whose residuals about
/// \p plane spread more than twice as widely as the median block's is left out: not locally planar, it is clutter
/// the label took (a tree in front of the wall), whose block mean would decide the test.
std::vector<PlaneFit> blockColumnFits(const cv::Mat& disparity_px, const cv::Mat& facades, std::uint16_t id,
                                      const Plane& plane, const Box& box, double band_px, int block_px,
                                      std::vector<int>& blocks)
{
  struct Block
  {
    std::size_t column = 0, n = 0;
    double u = 0, v = 0, d = 0, spread = 0;  // means, and the variance of the residuals about their mean
  };
  std::vector<Block> list;
  for (int v0 = box.v0 / block_px * block_px; v0 <= box.v1; v0 += block_px)
    for (int u0 = box.u0 / block_px * block_px; u0 <= box.u1; u0 += block_px) {
      std::size_t n = 0;
      double su = 0, sv = 0, sd = 0, sr = 0, srr = 0;
      for (int v = v0; v < std::min(v0 + block_px, disparity_px.rows); ++v) {
        const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
        const float* d = disparity_px.ptr<float>(v);
        for (int u = u0; u < std::min(u0 + block_px, disparity_px.cols); ++u) {
          if (label[u] != id || !isValidDisparity(d[u]))
            continue;
          const double r = d[u] - plane.disparityAt(u, v);
          if (!(std::abs(r) < band_px))
            continue;
          ++n, su += u, sv += v, sd += d[u], sr += r, srr += r * r;
        }
      }
      if (n > 0) {
        const double w = static_cast<double>(n);
        list.push_back({static_cast<std::size_t>(u0 / block_px), n, su / w, sv / w, sd / w,
                        std::max(0.0, srr / w - (sr / w) * (sr / w))});
      }
    }
  std::vector<PlaneFit> columns(static_cast<std::size_t>((disparity_px.cols + block_px - 1) / block_px));
  blocks.assign(columns.size(), 0);
  if (list.empty())
    return columns;
  std::vector<double> spreads;
  for (const Block& b : list)
    spreads.push_back(b.spread);
  std::nth_element(spreads.begin(), spreads.begin() + static_cast<std::ptrdiff_t>(spreads.size() / 2), spreads.end());
  const double limit = 4.0 * spreads[spreads.size() / 2];  // variance: twice the median spread
  for (const Block& b : list)
    if (b.spread <= limit) {
      columns[b.column].addMean(b.u, b.v, b.d, b.n);
      ++blocks[b.column];
    }
  return columns;
}

/// The least-squares plane of facade \p id's pixels in columns [u_begin, u_end) within band_px of \p plane,
/// twice (the second band around the first fit); \p plane stays when a fit is degenerate.
void refitPiece(const cv::Mat& disparity_px, const cv::Mat& facades, std::uint16_t id, const Box& box, double band_px,
                Plane& plane)
{
  for (int round = 0; round < 2; ++round) {
    PlaneFit fit;
    for (int v = box.v0; v <= box.v1; ++v) {
      const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
      const float* d = disparity_px.ptr<float>(v);
      for (int u = box.u0; u <= box.u1; ++u)
        if (label[u] == id && isValidDisparity(d[u]) && plane.residualPx(u, v, d[u]) < band_px)
          fit.add(u, v, d[u]);
    }
    Plane fitted;
    if (fit.solve(fitted))
      plane = fitted;
  }
}

/// For each row of \p box, the first column of the right one of two neighbouring pieces of a split facade (its
/// pixels: \p members): where the two planes meet, when that line crosses [lo, hi] in every row (two walls that
/// meet in view meet there), else the one column in [lo, hi] that minimises the two planes' residuals, truncated at
/// band_px, over the pixels with a valid disparity (one row's few pixels would decide by their noise).
std::vector<int> rowBoundaries(const cv::Mat& disparity_px, const cv::Mat& facades, const Members& members,
                               const Box& box, const Plane& left, const Plane& right, int lo, int hi, double band_px)
{
  std::vector<int> rows(static_cast<std::size_t>(box.v1 - box.v0 + 1), lo);
  const double da = left.a() - right.a();
  bool meet = std::abs(da) > 0.0;
  for (int v = box.v0; v <= box.v1 && meet; ++v) {
    const double u = -((left.b() - right.b()) * v + (left.c() - right.c())) / da;
    meet = u >= lo && u <= hi;
    if (meet)
      rows[static_cast<std::size_t>(v - box.v0)] = static_cast<int>(std::ceil(u));
  }
  if (meet)
    return rows;
  // Columns [lo - 1, hi] hold what moving the boundary within the window changes.
  const int c0 = lo - 1;
  std::vector<double> cost_left(static_cast<std::size_t>(hi - c0 + 1), 0.0);
  std::vector<double> cost_right(cost_left.size(), 0.0);
  for (int v = box.v0; v <= box.v1; ++v) {
    const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
    const float* d = disparity_px.ptr<float>(v);
    for (int u = c0; u <= hi; ++u)
      if (members(label[u]) && isValidDisparity(d[u])) {
        cost_left[static_cast<std::size_t>(u - c0)] += std::min(left.residualPx(u, v, d[u]), band_px);
        cost_right[static_cast<std::size_t>(u - c0)] += std::min(right.residualPx(u, v, d[u]), band_px);
      }
  }
  int boundary = lo;
  double best_cost = std::numeric_limits<double>::infinity();
  double left_sum = 0.0, right_sum = std::accumulate(cost_right.begin(), cost_right.end(), 0.0);
  for (int u = c0; u <= hi; ++u) {  // boundary u: columns < u left, >= u right
    if (u >= lo && left_sum + right_sum < best_cost) {
      best_cost = left_sum + right_sum;
      boundary = u;
    }
    left_sum += cost_left[static_cast<std::size_t>(u - c0)];
    right_sum -= cost_right[static_cast<std::size_t>(u - c0)];
  }
  std::fill(rows.begin(), rows.end(), boundary);
  return rows;
}

}  // namespace

std::vector<int> splitFacadesAtCreases(const cv::Mat& disparity_px, std::vector<Plane>& planes, cv::Mat& facades,
                                       double test_band_px, double refit_band_px, int block_px, double min_ratio,
                                       double min_f, double min_share, int max_pieces,
                                       const std::function<bool(const Plane&)>& accept)
{
  if (disparity_px.type() != CV_32FC1 || facades.type() != CV_16UC1 || facades.size() != disparity_px.size())
    throw InputError("splitFacadesAtCreases: needs a CV_32FC1 disparity map and CV_16UC1 facades of its size");
  if (!(block_px >= 1) || !(test_band_px > 0.0) || !(refit_band_px > 0.0) || !(min_share > 0.0 && min_share < 0.5) ||
      !(max_pieces >= 1))
    throw InputError(
        "splitFacadesAtCreases: block_px >= 1, bands > 0, min_share in (0, 0.5) and max_pieces >= 1 expected");
  const std::size_t facade_count = planes.size();
  std::vector<int> parent(facade_count);
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<Box> boxes(facade_count);
  for (int v = 0; v < facades.rows; ++v) {
    const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
    for (int u = 0; u < facades.cols; ++u)
      if (label[u] > 0 && label[u] <= facade_count)
        boxes[label[u] - 1U].add(u, v);
  }
  const auto inf = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < facade_count; ++k) {
    if (boxes[k].empty() || max_pieces < 2)
      continue;
    const auto id = static_cast<std::uint16_t>(k + 1);
    std::vector<int> blocks;
    const std::vector<PlaneFit> columns =
        blockColumnFits(disparity_px, facades, id, planes[k], boxes[k], test_band_px, block_px, blocks);
    const int c0 = boxes[k].u0 / block_px, c1 = boxes[k].u1 / block_px + 1;  // the facade's block columns [c0, c1)
    const int n = c1 - c0;
    const int total_blocks = std::accumulate(blocks.begin(), blocks.end(), 0);
    double total = 0.0;
    for (const PlaneFit& column : columns)
      total += static_cast<double>(column.count());
    if (!(total > 0.0))
      continue;
    // RSS of one plane over the block columns [c0 + i, c0 + j); infinite for a piece with fewer than
    // kMinPieceColumns non-empty columns or less than min_share of the pixels.
    std::vector<double> piece_rss(static_cast<std::size_t>((n + 1) * (n + 1)), inf);
    std::vector<PlaneFit> piece_fit(static_cast<std::size_t>((n + 1) * (n + 1)));
    const auto at = [n](int i, int j) { return static_cast<std::size_t>(i * (n + 1) + j); };
    for (int i = 0; i < n; ++i) {
      PlaneFit fit;
      int filled = 0;
      for (int j = i + 1; j <= n; ++j) {
        const PlaneFit& column = columns[static_cast<std::size_t>(c0 + j - 1)];
        fit.merge(column);
        filled += column.count() > 0 ? 1 : 0;
        piece_fit[at(i, j)] = fit;
        if (filled >= kMinPieceColumns && static_cast<double>(fit.count()) >= min_share * total) {
          const double rss = fit.residualSumOfSquares();
          if (std::isfinite(rss))
            piece_rss[at(i, j)] = rss;
        }
      }
    }
    // The least RSS over the block columns cut into p pieces (dynamic programming over the cut columns).
    const int most = std::min(max_pieces, n);
    std::vector<std::vector<double>> best(static_cast<std::size_t>(most + 1), std::vector<double>(n + 1, inf));
    std::vector<std::vector<int>> cut(static_cast<std::size_t>(most + 1), std::vector<int>(n + 1, -1));
    best[0][0] = 0.0;
    for (int p = 1; p <= most; ++p)
      for (int j = 1; j <= n; ++j)
        for (int i = p - 1; i < j; ++i) {
          const double r = best[static_cast<std::size_t>(p - 1)][static_cast<std::size_t>(i)] + piece_rss[at(i, j)];
          if (r < best[static_cast<std::size_t>(p)][static_cast<std::size_t>(j)]) {
            best[static_cast<std::size_t>(p)][static_cast<std::size_t>(j)] = r;
            cut[static_cast<std::size_t>(p)][static_cast<std::size_t>(j)] = i;
          }
        }
    // One more piece while the blocks pass the split test with it.
    int pieces = 1;
    while (pieces < most) {
      const double rss_now = best[static_cast<std::size_t>(pieces)][static_cast<std::size_t>(n)];
      const double rss_next = best[static_cast<std::size_t>(pieces + 1)][static_cast<std::size_t>(n)];
      if (!std::isfinite(rss_now) || !std::isfinite(rss_next) ||
          !splitTest(rss_now, rss_next, total, total_blocks, pieces + 1, min_ratio, min_f).passes)
        break;
      ++pieces;
    }
    if (pieces < 2)
      continue;
    // The pieces' block columns and planes, left to right.
    std::vector<int> ends(static_cast<std::size_t>(pieces + 1));
    ends[static_cast<std::size_t>(pieces)] = n;
    for (int p = pieces; p >= 1; --p)
      ends[static_cast<std::size_t>(p - 1)] = cut[static_cast<std::size_t>(p)][static_cast<std::size_t>(ends[p])];
    std::vector<Plane> piece_planes(static_cast<std::size_t>(pieces));
    bool solved = true;
    for (int p = 0; p < pieces && solved; ++p)
      solved = piece_fit[at(ends[static_cast<std::size_t>(p)], ends[static_cast<std::size_t>(p + 1)])].solve(
          piece_planes[static_cast<std::size_t>(p)]);
    if (!solved)
      continue;
    // Where the labels change, within two blocks of each cut: placed from the blocks' planes, then again from the
    // planes refitted to the pieces. Piece 0 keeps the facade's label; the others are new facades.
    const Box box = boxes[k];
    Members members{id, static_cast<std::uint16_t>(planes.size() + 1),
                    static_cast<std::uint16_t>(planes.size() + static_cast<std::size_t>(pieces) - 1)};
    if (planes.size() + static_cast<std::size_t>(pieces) > std::numeric_limits<std::uint16_t>::max())
      break;
    const auto labelOf = [&](int p) { return p == 0 ? id : static_cast<std::uint16_t>(members.first_new + p - 1); };
    const auto keepWhole = [&] {  // every piece back to the facade's label
      for (int v = box.v0; v <= box.v1; ++v) {
        std::uint16_t* label = facades.ptr<std::uint16_t>(v);
        for (int u = box.u0; u <= box.u1; ++u)
          if (members(label[u]))
            label[u] = id;
      }
    };
    std::vector<Box> piece_boxes;
    for (int round = 0; round < 2; ++round) {
      std::vector<std::vector<int>> row_cuts;  // per cut, the first column of its right piece in each row
      for (int p = 1; p < pieces; ++p) {
        const int cut_px = (c0 + ends[static_cast<std::size_t>(p)]) * block_px;
        const int lo = std::max(box.u0 + 1, cut_px - 2 * block_px), hi = std::min(box.u1, cut_px + 2 * block_px);
        row_cuts.push_back(
            rowBoundaries(disparity_px, facades, members, box, piece_planes[static_cast<std::size_t>(p - 1)],
                          piece_planes[static_cast<std::size_t>(p)], lo, std::max(lo, hi), test_band_px));
      }
      piece_boxes.assign(static_cast<std::size_t>(pieces), Box());
      for (int v = box.v0; v <= box.v1; ++v) {
        std::uint16_t* label = facades.ptr<std::uint16_t>(v);
        const auto row = static_cast<std::size_t>(v - box.v0);
        for (int u = box.u0; u <= box.u1; ++u) {
          if (!members(label[u]))
            continue;
          int p = 0;
          while (p + 1 < pieces && u >= row_cuts[static_cast<std::size_t>(p)][row])
            ++p;
          label[u] = labelOf(p);
          piece_boxes[static_cast<std::size_t>(p)].add(u, v);
        }
      }
      if (std::any_of(piece_boxes.begin(), piece_boxes.end(), [](const Box& b) { return b.empty(); }))
        break;
      for (int p = 0; p < pieces; ++p)
        refitPiece(disparity_px, facades, labelOf(p), piece_boxes[static_cast<std::size_t>(p)], refit_band_px,
                   piece_planes[static_cast<std::size_t>(p)]);
    }
    if (std::any_of(piece_boxes.begin(), piece_boxes.end(), [](const Box& b) { return b.empty(); })) {
      // A boundary left a piece without pixels: the facade stays whole.
      keepWhole();
      continue;
    }
    // Each cut once more, on the pieces as now labelled: a piece left with less than min_share of the facade's
    // pixels joins the neighbour it is least distinct from, and two neighbours the test no longer tells apart (a
    // piece that only held the mixed blocks a crease runs through) become one, the least distinct pair first.
    std::vector<std::uint16_t> piece_labels;
    for (int p = 0; p < pieces; ++p)
      piece_labels.push_back(labelOf(p));
    std::size_t facade_pixels = 0;
    for (int v = box.v0; v <= box.v1; ++v) {
      const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
      for (int u = box.u0; u <= box.u1; ++u)
        facade_pixels += members(label[u]) ? 1 : 0;
    }
    while (piece_labels.size() > 1) {
      std::vector<PlaneFit> fits;
      std::vector<int> block_counts;
      std::vector<std::size_t> pixel_counts;
      for (std::size_t p = 0; p < piece_labels.size(); ++p) {
        std::vector<int> piece_blocks;
        PlaneFit fit;
        for (const PlaneFit& column : blockColumnFits(disparity_px, facades, piece_labels[p], piece_planes[p],
                                                      piece_boxes[p], test_band_px, block_px, piece_blocks))
          fit.merge(column);
        fits.push_back(fit);
        block_counts.push_back(std::accumulate(piece_blocks.begin(), piece_blocks.end(), 0));
        std::size_t count = 0;
        const Box& b = piece_boxes[p];
        for (int v = b.v0; v <= b.v1; ++v) {
          const std::uint16_t* label = facades.ptr<std::uint16_t>(v);
          for (int u = b.u0; u <= b.u1; ++u)
            count += label[u] == piece_labels[p] ? 1 : 0;
        }
        pixel_counts.push_back(count);
      }
      std::vector<double> ratios;
      std::vector<bool> passes;
      for (std::size_t p = 0; p + 1 < piece_labels.size(); ++p) {
        PlaneFit both = fits[p];
        both.merge(fits[p + 1]);
        const SplitTest test =
            splitTest(both.residualSumOfSquares(), fits[p].residualSumOfSquares() + fits[p + 1].residualSumOfSquares(),
                      static_cast<double>(both.count()), block_counts[p] + block_counts[p + 1], 2, min_ratio, min_f);
        ratios.push_back(test.ratio);
        passes.push_back(test.passes);
      }
      std::size_t pair = ratios.size();
      for (std::size_t p = 0; p < piece_labels.size() && pair == ratios.size(); ++p)
        if (static_cast<double>(pixel_counts[p]) < min_share * static_cast<double>(facade_pixels)) {
          if (p == 0)
            pair = 0;
          else if (p + 1 == piece_labels.size())
            pair = p - 1;
          else
            pair = ratios[p - 1] <= ratios[p] ? p - 1 : p;
        }
      if (pair == ratios.size()) {
        double weakest = inf;
        for (std::size_t p = 0; p < ratios.size(); ++p)
          if (!passes[p] && ratios[p] < weakest) {
            weakest = ratios[p];
            pair = p;
          }
      }
      if (pair == ratios.size())
        break;
      // Piece pair + 1 joins piece pair.
      const std::uint16_t from = piece_labels[pair + 1], to = piece_labels[pair];
      Box& joined = piece_boxes[pair];
      const Box& other = piece_boxes[pair + 1];
      for (int v = other.v0; v <= other.v1; ++v) {
        std::uint16_t* label = facades.ptr<std::uint16_t>(v);
        for (int u = other.u0; u <= other.u1; ++u)
          if (label[u] == from)
            label[u] = to;
      }
      joined.add(other);
      PlaneFit both = fits[pair];
      both.merge(fits[pair + 1]);
      both.solve(piece_planes[pair]);
      refitPiece(disparity_px, facades, to, joined, refit_band_px, piece_planes[pair]);
      piece_labels.erase(piece_labels.begin() + static_cast<std::ptrdiff_t>(pair) + 1);
      piece_planes.erase(piece_planes.begin() + static_cast<std::ptrdiff_t>(pair) + 1);
      piece_boxes.erase(piece_boxes.begin() + static_cast<std::ptrdiff_t>(pair) + 1);
    }
    // The pieces left take the facade's label and the next new ones, in order (a piece's new label is never above
    // its old one, nor that of a piece after it).
    for (std::size_t p = 1; p < piece_labels.size(); ++p) {
      const auto target = static_cast<std::uint16_t>(members.first_new + p - 1);
      if (piece_labels[p] == target)
        continue;
      const Box& b = piece_boxes[p];
      for (int v = b.v0; v <= b.v1; ++v) {
        std::uint16_t* label = facades.ptr<std::uint16_t>(v);
        for (int u = b.u0; u <= b.u1; ++u)
          if (label[u] == piece_labels[p])
            label[u] = target;
      }
    }
    if (accept && !std::all_of(piece_planes.begin(), piece_planes.end(), accept)) {
      // A piece the caller would not keep as a facade (a plane tilted off vertical, fitted to a mixed region):
      // the facade stays whole.
      keepWhole();
      continue;
    }
    planes[k] = piece_planes[0];
    for (std::size_t p = 1; p < piece_labels.size(); ++p) {
      planes.push_back(piece_planes[p]);
      parent.push_back(static_cast<int>(k));
    }
  }
  return parent;
}

}  // namespace facade
