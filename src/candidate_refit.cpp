#include "candidate_refit.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Core>

#include "candidate_geometry.h"

namespace facade::detail {

namespace {

// Two candidates are one plane when the F statistic of fitting their union with one plane stays below kMergeF (the
// 99.9 % point of F(3, ∞) is 5.4; the margin absorbs noise that is not quite independent), and their supports share
// at least kMinSharedEdges lattice edges.
constexpr double kMergeF = 10.0;
constexpr int kMinSharedEdges = 5;
// A candidate is split in two when the F statistic of fitting its support with two planes instead of one exceeds
// kSplitF (one facade measures below 10, two far facades sharing a candidate 60-1400), each part holding at least
// kMinSplitShare of the candidate's pixels and kMinSplitPoints coarse lattice points (and min_support_share).
constexpr double kSplitF = 50.0;
constexpr double kMinSplitShare = 0.1;
constexpr std::size_t kMinSplitPoints = 30;
// The final fit of a candidate leaves out its crossing strips (Refitter::fitOutsideStrips), unless a strip holds at
// least kCoincidentShare of its support (two candidates along one surface, not crossing) or what is left is less than
// kMinFitShare of it.
constexpr double kCoincidentShare = 0.5;
constexpr double kMinFitShare = 0.25;

}  // namespace

// Each pass fits every candidate to the pixels it explains. The gate starts at the inlier threshold and then
// follows the candidate's own robust scale (kGateSigmas of it): clutter whose local surface stands off the plane
// leaves the support, while the facade's own pixels, averaged, stay well inside. The first pass gives pixels in
// extraction order (RANSAC's own priority); after each pass the tightest gate goes first.

Refitter::Refitter(const Options& options, const Lattice& coarse, const Lattice& lattice, PassBuffers& coarse_buffers,
                   PassBuffers& full_buffers)
    : options_(options),
      threshold_(options.thresholdPx()),
      coarse_(coarse),
      lattice_(lattice),
      coarse_buffers_(coarse_buffers),
      full_buffers_(full_buffers)
{
}

void Refitter::refit(CandidateSet& set)
{
  set.resetPriority(threshold_);
  set.setFitsCurrent(false);
  passes(set);
}

void Refitter::settle(CandidateSet& set, const std::optional<StereoCalibration>& calibration)
{
  // Candidates that are two planes are split, and those that are one plane merged, once the rounds are over; then
  // the refit passes go on from there.
  const bool split = splitCompound(set);
  if (mergeCoplanar(set) || split)
    passes(set);
  // A split that a few stray pixels caused (a strip of wall at the foot of the ground's band) leaves two halves of
  // one plane once the passes have shed them: those merge back.
  if (split && mergeCoplanar(set))
    passes(set);
  // With resplit, a candidate that grew over two facades during those passes (a facade and the far one beside it,
  // joined at their corner) is split once more, its halves settled by passes and merged back where they are one.
  // Without a calibration every candidate is tested: verticality needs the camera's intrinsics.
  const bool gated = calibration && options_.split.resplit_max_tilt_deg < 90.0;
  if (options_.split.resplit && splitCompound(set, gated ? calibration : std::nullopt)) {
    passes(set);
    if (mergeCoplanar(set))
      passes(set);
  }
}

void Refitter::coarseSupport(const CandidateSet& set, std::vector<pcl::Indices>& support)
{
  fitSupport(coarse_, set.planes(), threshold_, set.gates(), set.order(), set.siblings(), coarse_buffers_, &support,
             nullptr);
}

std::vector<PlaneFit> Refitter::finalFits(const CandidateSet& set, std::vector<pcl::Indices>& support,
                                          std::vector<pcl::Indices>& left_out)
{
  std::vector<PlaneFit> full = fitSupport(lattice_, set.planes(), threshold_, set.gates(), set.order(), set.siblings(),
                                          full_buffers_, &support, nullptr);
  return fitOutsideStrips(set, std::move(full), left_out);
}

void Refitter::passes(CandidateSet& set)
{
  const int count = options_.refit.enabled ? options_.refit.iterations : 0;
  for (int pass = 0; pass < count; ++pass) {
    const std::vector<PlaneFit> fits = fitSupport(coarse_, set.planes(), threshold_, set.gates(), set.order(),
                                                  set.siblings(), coarse_buffers_, nullptr, &gates_);
    for (std::size_t k = 0; k < set.size(); ++k) {
      Candidate& candidate = set[k];
      Plane refitted;
      Eigen::Matrix3d covariance;
      double rms = 0.0;
      if (fits[k].solve(refitted, covariance, rms))
        candidate.plane = refitted;
      if (!gates_[k].empty())
        candidate.gate = gates_[k].gate();
      candidate.fit = fits[k];
    }
    // A plane that cuts through clutter and a facade at an angle has a wide spread of local-mean residuals and
    // must not keep pixels a true facade plane explains closely.
    set.sortByGate();
    set.setFitsCurrent(true);
  }
}

bool Refitter::afterPass(const CandidateSet& set) const
{
  return set.fitsCurrent() && coarse_buffers_.owner.size() == coarse_.disparity.total();
}

/// Two far facades at similar disparity (or a far facade and the ground) fit one plane within the inlier
/// threshold, and the refit cannot pull them apart. The two parts are those of the best straight cut of the
/// candidate's pixels on the coarse lattice, between two columns or two rows (bestStraightCut): facades are
/// vertical, so the edge between two of them is near-vertical in the image, and where a facade meets the ground
/// near-horizontal. Above kSplitF (the converse of the merge test) the candidate keeps the first part's plane and
/// the second part becomes a new candidate. The two halves are siblings from then on: they share pixels by the
/// nearer local mean (assignOwners). Consensus samples go to the nearer plane. The next passes go on from the
/// current gates, the split planes first with the noise of their local means as gate. The vertical test with
/// \p vertical_in is the second one's: facades and a plane through two of them are vertical, the ground and most
/// clutter candidates are not.
bool Refitter::splitCompound(CandidateSet& set, const std::optional<StereoCalibration>& vertical_in)
{
  if (!options_.refit.enabled || !options_.split.enabled || coarse_.local_mean.empty() || !afterPass(set))
    return false;
  const Lattice& coarse = coarse_;
  const Lattice& lattice = lattice_;
  PassBuffers& buffers = coarse_buffers_;
  const std::size_t n = set.size();
  const int width = coarse.disparity.cols, height = coarse.disparity.rows;
  const double stride = coarse.stride;
  const std::size_t min_part = std::max<std::size_t>(
      options_.minSupportPx(lattice.disparity.total()) / (coarse.stride * coarse.stride), kMinSplitPoints);
  // The candidates large enough for two parts, each with a slot of column and row fits. The last pass's runs are
  // the candidates' pixels (their fits count them).
  const auto minPartSize = [&](std::size_t k) {
    return std::max(min_part, static_cast<std::size_t>(kMinSplitShare * set[k].fit.count()));
  };
  std::vector<int> slot(n, -1);
  int slots = 0;
  // |n_y| of the unit metric normal is the sine of the plane's tilt from vertical.
  const double max_vertical = std::sin(options_.split.resplit_max_tilt_deg * M_PI / 180.0);
  for (std::size_t k = 0; k < n; ++k)
    if (set[k].fit.count() >= 2 * minPartSize(k) &&
        (!vertical_in || std::abs(set[k].plane.metric(*vertical_in).normal.y()) <= max_vertical))
      slot[k] = slots++;
  if (slots == 0)
    return false;
  // The fits of each candidate's pixels in each lattice column and row; a cut between two columns (rows) splits
  // them into the fits of the prefix and the suffix. Rows add run by run, columns a few sums per pixel.
  std::vector<PlaneFit::ColumnSums> column_sums(static_cast<std::size_t>(slots) * width);
  std::vector<PlaneFit> row_fits(static_cast<std::size_t>(slots) * height);
  for (int y = 0; y < height; ++y) {
    const float* d = coarse.disparity.ptr<float>(y);
    const double v = stride * y;
    for (std::size_t r = buffers.row_begin[y]; r < buffers.row_begin[y + 1]; ++r) {
      const auto& run = buffers.runs[r];
      if (run.owner < 0 || slot[run.owner] < 0)
        continue;
      const auto s = static_cast<std::size_t>(slot[run.owner]);
      row_fits[s * height + y].addRun(run.x0, run.x1, stride, v, d + run.x0);
      PlaneFit::ColumnSums* columns = column_sums.data() + s * width;
      for (int x = run.x0; x < run.x1; ++x)
        columns[x].add(v, d[x]);
    }
  }
  std::vector<PlaneFit> columns(static_cast<std::size_t>(width)), rows;
  bool split_any = false;
  for (std::size_t k = 0; k < n && static_cast<int>(set.size()) < options_.ransac.max_planes; ++k) {
    if (slot[k] < 0)
      continue;
    Plane whole;
    Eigen::Matrix3d covariance;
    double rms = 0.0;
    if (!set[k].fit.solve(whole, covariance, rms))
      continue;
    const auto s = static_cast<std::size_t>(slot[k]);
    for (int x = 0; x < width; ++x) {
      columns[x] = PlaneFit();
      columns[x].addColumn(stride * x, column_sums[s * width + x]);
    }
    rows.assign(row_fits.begin() + static_cast<std::ptrdiff_t>(s * height),
                row_fits.begin() + static_cast<std::ptrdiff_t>((s + 1) * height));
    const StraightCut cut = bestStraightCut(columns, rows, minPartSize(k));
    Plane first_plane, second_plane;
    if (!cut.found() || !cut.first.solve(first_plane) || !cut.second.solve(second_plane) ||
        !(twoPlaneStatistic(set[k].fit, cut.first, cut.second) >= kSplitF))
      continue;
    // The second part's pixels change owner, so that the merge sees the split candidates as they are.
    const int second_index = static_cast<int>(set.size());
    for (int y = cut.by_columns ? 0 : cut.cut + 1; y < height; ++y)
      for (std::size_t r = buffers.row_begin[y]; r < buffers.row_begin[y + 1]; ++r) {
        const auto& run = buffers.runs[r];
        if (run.owner != static_cast<int>(k))
          continue;
        const int x0 = cut.by_columns ? std::max(run.x0, cut.cut + 1) : run.x0;
        if (x0 < run.x1)
          std::fill_n(buffers.owner.begin() + static_cast<std::ptrdiff_t>(y) * width + x0, run.x1 - x0, second_index);
      }
    // Each consensus sample goes to the plane nearer its full-resolution local mean.
    pcl::Indices keep, moved;
    for (const auto i : set[k].consensus) {
      const float local = lattice.local_mean.ptr<float>()[i];
      const double mean = std::isfinite(local) ? local : lattice.disparity.ptr<float>()[i];
      const double u = i % lattice.frame_width, v = i / lattice.frame_width;
      (std::abs(mean - first_plane.disparityAt(u, v)) <= std::abs(mean - second_plane.disparityAt(u, v)) ? keep : moved)
          .push_back(i);
    }
    const double gate = std::max(kGateSigmas * rms / options_.refit.smoothing_px, kMinGatePx);
    set.split(k, first_plane, cut.first, std::move(keep), second_plane, cut.second, std::move(moved), gate);
    split_any = true;
  }
  if (split_any)
    set.sortByGate();
  return split_any;
}

/// Two candidates whose supports touch on the coarse lattice are merged when one plane explains their union as
/// well as two do: an F-test on the residual sums of squares, (ΔRSS / 3) / (RSS / (n - 6)) below kMergeF. A wrong
/// plane through a facade keeps, as its support, the band where it crosses the true plane; the refit on a band
/// cannot turn the plane about the band's axis, so a facade can end up as two such bands side by side, each fitted
/// well and both tilted. Their union is the facade and one plane fits it. Two facades, even a few degrees apart,
/// fail the test by orders of magnitude. The survivor is the earlier candidate. The union's gate is that of the
/// part with more pixels (CandidateSet::merge): the wider of the two is, when a large candidate absorbs one of a
/// few dozen pixels, that small one's, the full threshold, as a candidate whose gate no pass has estimated yet has;
/// the next pass would then let the large candidate take, by priority, pixels that other surfaces explain
/// (synthetic seed 312: the support of a facade at 25.8 m, 5109 px and 3.5σ off its exact plane with the wider
/// gate, is 5997 px and 2.2σ off with this rule).
bool Refitter::mergeCoplanar(CandidateSet& set)
{
  if (set.size() < 2 || !afterPass(set))
    return false;
  const std::size_t n = set.size();
  std::vector<int> shared = sharedEdges(coarse_buffers_.owner, coarse_.disparity.cols, coarse_.disparity.rows, n);
  std::vector<bool> alive(n, true);
  bool merged_any = false;
  for (;;) {
    double best_f = kMergeF;
    std::size_t best_a = n, best_b = n;
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b) {
        if (!alive[a] || !alive[b] || shared[a * n + b] < kMinSharedEdges)
          continue;
        const double f = mergeStatistic(set[a].fit, set[b].fit);
        if (f < best_f)
          best_f = f, best_a = a, best_b = b;
      }
    if (best_a == n)
      break;
    set.merge(best_a, best_b);
    alive[best_b] = false;
    for (std::size_t c = 0; c < n; ++c) {
      // best_b's boundaries become best_a's.
      const std::size_t bc = std::min(best_b, c) * n + std::max(best_b, c);
      if (c != best_a && c != best_b)
        shared[std::min(best_a, c) * n + std::max(best_a, c)] += shared[bc];
    }
    merged_any = true;
  }
  // Survivors move down, keeping their gates and priority; a split half whose other half merged away (into it or
  // elsewhere) is a plain candidate. The passes go on from there.
  if (merged_any)
    set.compact(alive);
  return merged_any;
}

std::vector<PlaneFit> Refitter::fitOutsideStrips(const CandidateSet& set, std::vector<PlaneFit> full,
                                                 std::vector<pcl::Indices>& left_out) const
{
  const PassBuffers& buffers = full_buffers_;
  const Lattice& lattice = lattice_;
  left_out.assign(set.size(), pcl::Indices());
  const std::size_t n = set.size();
  const auto rows = static_cast<std::size_t>(lattice.disparity.rows);
  if (!options_.refit.enabled || lattice.local_mean.empty() || n < 2 || full.size() != n ||
      buffers.row_begin.size() != rows + 1)
    return full;
  const double stride = lattice.stride;
  const int cols = lattice.disparity.cols;
  // The strips of each row with a run of j, once: for each k whose plane comes within the strip's width of j's
  // in row y, the lattice points [lo, hi) where it does, at strips[strip_begin[y·n + j] .. strip_end[y·n + j]).
  struct Strip
  {
    std::size_t other;
    int lo, hi;
  };
  // Per pair, how the two planes differ along a row, and the strip's half-width.
  std::vector<PlanePair> pairs(n * n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k)
      pairs[j * n + k] =
          PlanePair(set[j].plane, set[k].plane, stride, cols, set[j].gate + std::min(set[j].gate, set[k].gate));
  std::vector<Strip> strips;
  strips.reserve(rows * n);  // a few strips per row and candidate at most, in practice
  std::vector<std::size_t> strip_begin(rows * n, 0), strip_end(rows * n, 0);
  std::vector<char> found(rows * n, 0);
  const auto findStrips = [&](std::size_t y, std::size_t j) {
    if (found[y * n + j])
      return;
    found[y * n + j] = 1;
    strip_begin[y * n + j] = strips.size();
    for (std::size_t k = 0; k < n; ++k) {
      if (k == j)
        continue;
      const RowSpan span = pairStrip(pairs[j * n + k], static_cast<double>(y), cols);
      if (span.lo < span.hi)
        strips.push_back({k, span.lo, span.hi});
    }
    strip_end[y * n + j] = strips.size();
  };
  const auto& runs = buffers.runs;
  // Pixels of j's support in its strip with k (full[j] holds all of j's support).
  std::vector<std::size_t> in_strip(n * n, 0);
  for (std::size_t y = 0; y < rows; ++y)
    for (std::size_t r = buffers.row_begin[y]; r < buffers.row_begin[y + 1]; ++r) {
      if (runs[r].owner < 0)
        continue;
      const auto j = static_cast<std::size_t>(runs[r].owner);
      findStrips(y, j);
      for (std::size_t s = strip_begin[y * n + j]; s < strip_end[y * n + j]; ++s)
        in_strip[j * n + strips[s].other] += static_cast<std::size_t>(
            std::max(0, std::min(strips[s].hi, runs[r].x1) - std::max(strips[s].lo, runs[r].x0)));
    }
  std::vector<char> crossing(n * n);
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t k = 0; k < n; ++k)
      crossing[j * n + k] =
          static_cast<double>(in_strip[j * n + k]) < kCoincidentShare * static_cast<double>(full[j].count());
  // Each run less its strips, as the runs between them.
  std::vector<PlaneFit> fits(n);
  std::vector<pcl::Indices> cut_out(n);
  std::vector<std::pair<int, int>> cuts;
  for (std::size_t y = 0; y < rows; ++y) {
    const float* d = lattice.disparity.ptr<float>(static_cast<int>(y));
    const double v = stride * static_cast<double>(y);
    for (std::size_t r = buffers.row_begin[y]; r < buffers.row_begin[y + 1]; ++r) {
      const auto& run = runs[r];
      if (run.owner < 0)
        continue;
      const auto j = static_cast<std::size_t>(run.owner);
      cuts.clear();
      for (std::size_t s = strip_begin[y * n + j]; s < strip_end[y * n + j]; ++s)
        if (crossing[j * n + strips[s].other] && strips[s].lo < run.x1 && strips[s].hi > run.x0)
          cuts.emplace_back(std::max(strips[s].lo, run.x0), std::min(strips[s].hi, run.x1));
      std::sort(cuts.begin(), cuts.end());
      const pcl::index_t frame_row =
          static_cast<pcl::index_t>(lattice.stride * static_cast<int>(y)) * lattice.frame_width;
      int x = run.x0;
      for (const auto& [lo, hi] : cuts) {
        if (lo > x)
          fits[j].addRun(x, lo, stride, v, d + x);
        appendRun(cut_out[j], frame_row, lattice.stride, std::max(x, lo), hi);
        x = std::max(x, hi);
      }
      if (x < run.x1)
        fits[j].addRun(x, run.x1, stride, v, d + x);
    }
  }
  for (std::size_t j = 0; j < n; ++j)
    if (static_cast<double>(fits[j].count()) >= kMinFitShare * static_cast<double>(full[j].count())) {
      full[j] = std::move(fits[j]);
      left_out[j] = std::move(cut_out[j]);
    }
  return full;
}

}  // namespace facade::detail
