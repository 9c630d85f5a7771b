#include "facade/plane_candidates.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include <pcl/sample_consensus/ransac.h>
#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "candidate_geometry.h"
#include "candidate_ransac.h"
#include "candidate_support.h"
#include "facade/errors.h"
#include "facade/plane_fit.h"
#include "facade/sac_model_normal_weighted_plane.h"
#include "facade/uvd_cloud.h"
#include "facade/valid_point_sampler.h"
#include "facade/window_normal_estimation.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::appendRun;
using detail::assignOwners;
using detail::bestStraightCut;
using detail::Clock;
using detail::fitSupport;
using detail::GateEstimate;
using detail::kGateSigmas;
using detail::kMinGatePx;
using detail::Lattice;
using detail::makeLattice;
using detail::mergeStatistic;
using detail::msSince;
using detail::pairStrip;
using detail::PassBuffers;
using detail::PlanePair;
using detail::RansacRound;
using detail::ransacRound;
using detail::RowSpan;
using detail::sharedEdges;
using detail::StraightCut;
using detail::twoPlaneStatistic;
using detail::unsupportedPixels;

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
// Refit passes but the last run on every kCoarseStride-th pixel in each direction: the planes converge just as well
// on a quarter of the pixels; the final support and covariance use them all.
constexpr int kCoarseStride = 2;

}  // namespace

std::string toString(CandidateStop stop)
{
  switch (stop) {
    case CandidateStop::Clustered:
      return "clustered";
    case CandidateStop::NoConsensus:
      return "no-consensus";
    case CandidateStop::MaxPlanes:
      return "max-planes";
    case CandidateStop::TooFewSamples:
      return "too-few-samples";
  }
  return "unknown";
}

void PlaneCandidateExtractor::Options::validate() const
{
  const auto fail = [](const std::string& what) { throw InputError("PlaneCandidateExtractor options: " + what); };
  if (sample_count < 3)
    fail("sample_count must be >= 3");
  if (window_px < 3 || window_px % 2 == 0)
    fail("window_px must be odd and >= 3");
  if (min_neighbours < 3)
    fail("min_neighbours must be >= 3");
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    fail("depth_scale must be finite and > 0");
  if (!(normal_weight >= 0.0 && normal_weight <= 1.0))
    fail("normal_weight must be in [0, 1]");
  if (!(thresholdPx() > 0.0) || !std::isfinite(thresholdPx()))
    fail("sigma_px · threshold_sigmas must be finite and > 0");
  if (!(clustered_fraction > 0.0 && clustered_fraction <= 1.0))
    fail("clustered_fraction must be in (0, 1]");
  if (max_iterations < 1)
    fail("max_iterations must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0))
    fail("confidence must be in (0, 1)");
  if (min_inliers < 3)
    fail("min_inliers must be >= 3");
  if (rounds < 1)
    fail("rounds must be >= 1");
  if (max_planes < 1)
    fail("max_planes must be >= 1");
  if (refit_iterations < 1)
    fail("refit_iterations must be >= 1");
  if (!(min_unsupported_share >= 0.0 && min_unsupported_share <= 1.0))
    fail("min_unsupported_share must be in [0, 1]");
  if (!(min_support_share >= 0.0 && min_support_share <= 1.0))
    fail("min_support_share must be in [0, 1]");
  if (!(resplit_max_tilt_deg >= 0.0 && resplit_max_tilt_deg <= 90.0))
    fail("resplit_max_tilt_deg must be in [0, 90]");
}

std::size_t PlaneCandidateExtractor::Options::minSupportPx(std::size_t frame_pixels) const
{
  return static_cast<std::size_t>(std::llround(min_support_share * static_cast<double>(frame_pixels)));
}

std::size_t PlaneCandidateExtractor::Options::minUnsupportedPx(std::size_t frame_pixels) const
{
  return static_cast<std::size_t>(std::llround(min_unsupported_share * static_cast<double>(frame_pixels)));
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::paper(double disparity_scale)
{
  if (!(disparity_scale > 0.0))
    throw InputError("disparity_scale must be > 0");
  Options options;
  options.sample_count = 2000;
  options.window_px = 5;
  options.depth_scale = 1.0;
  options.normal_weight = 1.0;
  options.sigma_px = 5.0 / disparity_scale;
  options.threshold_sigmas = 1.0;
  options.clustered_fraction = 0.8;
  options.refit = false;
  return options;
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::defaults(double disparity_scale)
{
  Options options = paper(disparity_scale);
  // Each difference from paper() is measured in docs/plane_candidates.md.
  options.depth_scale = 100.0;  // normals that tell facades apart (docs/normal_weight.md)
  options.sigma_px = 0.2;       // a disparity noise model in pixels, not the camera's raw units
  options.threshold_sigmas = 2.5;
  options.clustered_fraction = 0.97;  // the paper's 80 % leaves small facades unsampled
  options.max_planes = 20;
  options.refit = true;
  options.rounds = 2;
  options.split = true;    // far facades at similar disparity share one candidate otherwise
  options.resplit = true;  // and a candidate can grow over two facades after the split step
  options.min_support_share = 300.0 / (500.0 * 312.0);  // 0.19 %: 300 px at 500×312
  return options;
}

PlaneCandidateExtractor::Options PlaneCandidateExtractor::Options::preset(const std::string& name,
                                                                          double disparity_scale)
{
  if (name == "paper")
    return paper(disparity_scale);
  if (name == "default")
    return defaults(disparity_scale);
  throw InputError("unknown preset '" + name + "' (expected paper or default)");
}

namespace {

using Options = PlaneCandidateExtractor::Options;

/// The refit of §4 "Refit" in docs/plane_candidates.md, with its state across rounds: each candidate's local-mean
/// gate and the priority order, which the final support pass uses. Each pass fits every candidate to the pixels it
/// explains. The gate starts at the inlier threshold and then follows the candidate's own robust scale
/// (kGateSigmas of it): clutter whose local surface stands off the plane leaves the support, while the facade's own
/// pixels, averaged, stay well inside. The first pass gives pixels in extraction order (RANSAC's own priority);
/// after each pass the tightest gate goes first.
class Refitter
{
public:
  /// \p coarse_buffers, \p full_buffers: the per-pixel arrays of the passes on the coarse and the full lattice,
  /// kept by the caller from one frame to the next (one set for both would be resized, and so filled, twice a
  /// frame).
  Refitter(const Options& options, PassBuffers& coarse_buffers, PassBuffers& full_buffers)
      : options_(options),
        threshold_(options.thresholdPx()),
        coarse_buffers_(coarse_buffers),
        full_buffers_(full_buffers)
  {
  }

  /// The refit passes on \p coarse for every plane (none without options.refit).
  void refit(const Lattice& coarse, std::vector<Plane>& planes)
  {
    // Every refit starts afresh from extraction order and the full threshold: planes that gained neighbours in a
    // new round are judged again with them.
    gate_.assign(planes.size(), threshold_);
    sibling_.resize(planes.size(), -1);
    order_.resize(planes.size());
    for (std::size_t k = 0; k < order_.size(); ++k)
      order_[k] = k;
    last_fits_.clear();
    passes(coarse, planes);
  }

  /// Splits candidates whose support is two planes, after refit(): two far facades at similar disparity (or a far
  /// facade and the ground) fit one plane within the inlier threshold, and the refit cannot pull them apart. The
  /// two parts are those of the best straight cut of the candidate's pixels on the last pass's lattice, between
  /// two columns or two rows: facades are vertical, so the edge between two of them is near-vertical in the image,
  /// and where a facade meets the ground near-horizontal. The cut is the one with the largest F statistic of two
  /// planes against one; above kSplitF (the converse of the merge test) the candidate keeps the first part's plane
  /// and the second part becomes a new candidate. The two halves are siblings from then on: they share pixels by
  /// the nearer local mean (assignOwners). Consensus samples go to the nearer plane. The
  /// next passes() go on from the current gates, the split planes first with the noise of their local means as gate.
  /// Returns whether any split. With \p vertical_in, only the candidates whose metric plane in that calibration is
  /// within options.resplit_max_tilt_deg of vertical are tested (the second test: facades and a plane through two
  /// of them are vertical, the ground and most clutter candidates are not).
  bool splitCompound(const Lattice& coarse, std::vector<Plane>& planes, std::vector<pcl::Indices>& consensus,
                     const Lattice& lattice, const std::optional<StereoCalibration>& vertical_in = std::nullopt)
  {
    if (!options_.refit || !options_.split || coarse.local_mean.empty() || !afterPass(coarse, planes))
      return false;
    PassBuffers& buffers = buffersFor(coarse);
    const std::size_t n = planes.size();
    const int width = coarse.disparity.cols, height = coarse.disparity.rows;
    const double stride = coarse.stride;
    const std::size_t min_part = std::max<std::size_t>(
        options_.minSupportPx(lattice.disparity.total()) / (coarse.stride * coarse.stride), kMinSplitPoints);
    // The candidates large enough for two parts, each with a slot of column and row fits. The last pass's runs
    // are the candidates' pixels (last_fits_ counts them).
    const auto minPartSize = [&](std::size_t k) {
      return std::max(min_part, static_cast<std::size_t>(kMinSplitShare * last_fits_[k].count()));
    };
    std::vector<int> slot(n, -1);
    int slots = 0;
    // |n_y| of the unit metric normal is the sine of the plane's tilt from vertical.
    const double max_vertical = std::sin(options_.resplit_max_tilt_deg * M_PI / 180.0);
    for (std::size_t k = 0; k < n; ++k)
      if (last_fits_[k].count() >= 2 * minPartSize(k) &&
          (!vertical_in || std::abs(planes[k].metric(*vertical_in).normal.y()) <= max_vertical))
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
    std::vector<std::size_t> split_from;
    std::vector<double> split_gate;
    for (std::size_t k = 0; k < n && static_cast<int>(planes.size()) < options_.max_planes; ++k) {
      if (slot[k] < 0)
        continue;
      const std::size_t min_size = minPartSize(k);
      Plane whole;
      Eigen::Matrix3d covariance;
      double rms = 0.0;
      if (!last_fits_[k].solve(whole, covariance, rms))
        continue;
      const auto s = static_cast<std::size_t>(slot[k]);
      for (int x = 0; x < width; ++x) {
        columns[x] = PlaneFit();
        columns[x].addColumn(stride * x, column_sums[s * width + x]);
      }
      rows.assign(row_fits.begin() + static_cast<std::ptrdiff_t>(s * height),
                  row_fits.begin() + static_cast<std::ptrdiff_t>((s + 1) * height));
      const StraightCut best = bestStraightCut(columns, rows, min_size);
      const PlaneFit& first = best.first;
      const PlaneFit& second = best.second;
      const bool cut_columns = best.by_columns;
      const int cut = best.cut;
      const double tolerance = std::max(kGateSigmas * rms / options_.smoothing_px, kMinGatePx);
      Plane first_plane, second_plane;
      if (!best.found() || !first.solve(first_plane) || !second.solve(second_plane) ||
          !(twoPlaneStatistic(last_fits_[k], first, second) >= kSplitF))
        continue;
      // The second part's pixels change owner, so that the merge sees the split candidates as they are.
      const int second_index = static_cast<int>(planes.size());
      for (int y = cut_columns ? 0 : cut + 1; y < height; ++y)
        for (std::size_t r = buffers.row_begin[y]; r < buffers.row_begin[y + 1]; ++r) {
          const auto& run = buffers.runs[r];
          if (run.owner != static_cast<int>(k))
            continue;
          const int x0 = cut_columns ? std::max(run.x0, cut + 1) : run.x0;
          if (x0 < run.x1)
            std::fill_n(buffers.owner.begin() + static_cast<std::ptrdiff_t>(y) * width + x0, run.x1 - x0, second_index);
        }
      planes[k] = first_plane;
      planes.push_back(second_plane);
      last_fits_[k] = first;
      last_fits_.push_back(second);
      split_from.push_back(k);
      split_gate.push_back(tolerance);
      // Each consensus sample goes to the plane nearer its full-resolution local mean.
      pcl::Indices keep, moved;
      for (const auto i : consensus[k]) {
        const float local = lattice.local_mean.ptr<float>()[i];
        const double mean = std::isfinite(local) ? local : lattice.disparity.ptr<float>()[i];
        const double u = i % lattice.frame_width, v = i / lattice.frame_width;
        (std::abs(mean - first_plane.disparityAt(u, v)) <= std::abs(mean - second_plane.disparityAt(u, v)) ? keep
                                                                                                           : moved)
            .push_back(i);
      }
      consensus[k].swap(keep);
      consensus.push_back(std::move(moved));
    }
    if (split_from.empty())
      return false;
    gate_.resize(planes.size(), threshold_);
    sibling_.resize(planes.size(), -1);
    for (std::size_t s = 0; s < split_from.size(); ++s) {
      gate_[split_from[s]] = split_gate[s];
      gate_[n + s] = split_gate[s];
      sibling_[split_from[s]] = static_cast<int>(n + s);
      sibling_[n + s] = static_cast<int>(split_from[s]);
      order_.push_back(n + s);
    }
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return gate_[a] < gate_[b]; });
    return true;
  }

  /// Merges candidates that are one plane, after refit(): two candidates whose supports touch on the lattice of
  /// the last pass are merged when one plane explains their union as well as two do — an F-test on the residual
  /// sums of squares, (ΔRSS / 3) / (RSS / (n - 6)) below kMergeF. A wrong plane through a facade keeps, as its
  /// support, the band where it crosses the true plane; the refit on a band cannot turn the plane about the band's
  /// axis, so a facade can end up as two such bands side by side, each fitted well and both tilted. Their union
  /// is the facade and one plane fits it. Two facades, even a few degrees apart, fail the test by orders of
  /// magnitude. The survivor is the earlier candidate; consensus sets are joined. Returns whether any merged.
  bool mergeCoplanar(const Lattice& coarse, std::vector<Plane>& planes, std::vector<pcl::Indices>& consensus)
  {
    // Only after refit() on this lattice, and with something to merge.
    if (planes.size() < 2 || !afterPass(coarse, planes))
      return false;
    // Shared lattice edges between the supports of each pair of candidates.
    const std::size_t n = planes.size();
    std::vector<int> shared = sharedEdges(buffersFor(coarse).owner, coarse.disparity.cols, coarse.disparity.rows, n);
    std::vector<PlaneFit> fits = last_fits_;
    std::vector<bool> alive(n, true);
    sibling_.resize(n, -1);
    bool merged_any = false;
    for (;;) {
      double best_f = kMergeF;
      std::size_t best_a = n, best_b = n;
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) {
          if (!alive[a] || !alive[b] || shared[a * n + b] < kMinSharedEdges)
            continue;
          const double f = mergeStatistic(fits[a], fits[b]);
          if (f < best_f)
            best_f = f, best_a = a, best_b = b;
        }
      if (best_a == n)
        break;
      // The union's gate is that of the part with more pixels, whose local-mean spread it mostly is. The wider of
      // the two is, when a large candidate absorbs one of a few dozen pixels, that small one's: the full threshold,
      // as a candidate whose gate no pass has estimated yet has. The next pass then lets the large candidate take,
      // by priority, pixels that other surfaces explain (synthetic seed 312: the support of a facade at 25.8 m,
      // 5109 px and 3.5σ off its exact plane with the wider gate, is 5997 px and 2.2σ off with this rule).
      if (fits[best_b].count() > fits[best_a].count())
        gate_[best_a] = gate_[best_b];
      fits[best_a].merge(fits[best_b]);
      fits[best_a].solve(planes[best_a]);
      alive[best_b] = false;
      for (std::size_t c = 0; c < n; ++c) {
        // best_b's boundaries become best_a's.
        const std::size_t bc = std::min(best_b, c) * n + std::max(best_b, c);
        if (c != best_a && c != best_b)
          shared[std::min(best_a, c) * n + std::max(best_a, c)] += shared[bc];
      }
      consensus[best_a].insert(consensus[best_a].end(), consensus[best_b].begin(), consensus[best_b].end());
      std::sort(consensus[best_a].begin(), consensus[best_a].end());
      merged_any = true;
    }
    if (!merged_any)
      return false;
    // Survivors move down, keeping their gates and order; a split half whose other half merged away (into it or
    // elsewhere) is a plain candidate. passes() goes on from there.
    std::vector<int> moved_to(n, -1);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < n; ++k)
      if (alive[k]) {
        planes[kept] = planes[k];
        consensus[kept] = std::move(consensus[k]);
        gate_[kept] = gate_[k];
        moved_to[k] = static_cast<int>(kept++);
      }
    std::vector<int> siblings(kept, -1);
    for (std::size_t k = 0; k < n; ++k)
      if (alive[k] && sibling_[k] >= 0)
        siblings[static_cast<std::size_t>(moved_to[k])] = moved_to[static_cast<std::size_t>(sibling_[k])];
    sibling_ = std::move(siblings);
    std::vector<std::size_t> order;
    for (const std::size_t k : order_)
      if (alive[k])
        order.push_back(static_cast<std::size_t>(moved_to[k]));
    order_ = std::move(order);
    planes.resize(kept);
    consensus.resize(kept);
    gate_.resize(kept);
    return true;
  }

  /// options_.refit_iterations passes on \p coarse from the current gates and order (after splitCompound() or
  /// mergeCoplanar()): each fits every plane to the pixels it explains, then follows its gate and the order.
  void passes(const Lattice& coarse, std::vector<Plane>& planes)
  {
    const int count = options_.refit ? options_.refit_iterations : 0;
    for (int pass = 0; pass < count; ++pass) {
      last_fits_ =
          fitSupport(coarse, planes, threshold_, gate_, order_, sibling_, buffersFor(coarse), nullptr, &gates_);
      const auto& fits = last_fits_;
      for (std::size_t k = 0; k < planes.size(); ++k) {
        Plane refitted;
        Eigen::Matrix3d covariance;
        double rms = 0.0;
        if (fits[k].solve(refitted, covariance, rms))
          planes[k] = refitted;
        if (!gates_[k].empty())
          gate_[k] = gates_[k].gate();
      }
      // A plane that cuts through clutter and a facade at an angle has a wide spread of local-mean residuals and
      // must not keep pixels a true facade plane explains closely.
      std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return gate_[a] < gate_[b]; });
    }
  }

  /// \p full, the fits of the last support() call on \p lattice, each without the pixels of its crossing strips:
  /// where another candidate's plane comes within gate_j + min(gate_j, gate_k) of its own. There, which of the two
  /// takes a pixel depends on the pixel's own noise: its local mean lies within a gate of either plane. The first in
  /// priority takes those nearer it, so what each keeps of the strip is a sample selected by its noise, which tilts
  /// its plane: far facades' slope along the rows was off by 1.6-2.2 times its stated σ at the median, near ones' d²
  /// had a tail twice χ²'s (docs/plane_candidates.md). The strips are drawn by the two planes alone, whatever the
  /// pixels, so what is left is a sample its noise did not choose. The min keeps a candidate of wide spread
  /// (clutter, or one no pass has gated) from cutting more than twice the candidate's own gate. A strip holding
  /// kCoincidentShare of the support or more is no crossing but two candidates along one surface, where priority
  /// decides: it stays. A fit that would keep less than kMinFitShare of its support stays whole. Only with
  /// local-mean gates (the refit); the supports themselves are unchanged.
  /// The pixels left out of each fit (frame lattice indices, sorted) go to \p left_out.
  std::vector<PlaneFit> fitOutsideStrips(const Lattice& lattice, const std::vector<Plane>& planes,
                                         std::vector<PlaneFit> full, std::vector<pcl::Indices>& left_out) const
  {
    const PassBuffers& buffers = buffersFor(lattice);
    left_out.assign(planes.size(), pcl::Indices());
    const std::size_t n = planes.size();
    const auto rows = static_cast<std::size_t>(lattice.disparity.rows);
    if (!options_.refit || lattice.local_mean.empty() || n < 2 || gate_.size() != n || full.size() != n ||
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
        pairs[j * n + k] = PlanePair(planes[j], planes[k], stride, cols, gate_[j] + std::min(gate_[j], gate_[k]));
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

  /// Support (frame lattice indices) and least-squares fits of every plane on \p lattice.
  std::vector<PlaneFit> support(const Lattice& lattice, const std::vector<Plane>& planes,
                                std::vector<pcl::Indices>& support)
  {
    return fitSupport(lattice, planes, threshold_, gate_, order_, sibling_, buffersFor(lattice), &support, nullptr);
  }

private:
  const Options& options_;
  double threshold_;
  std::vector<double> gate_;
  std::vector<std::size_t> order_;
  std::vector<int> sibling_;  ///< the other half of each split candidate, -1: none

  /// Whether a pass of this frame on \p coarse left its fits of \p planes and its owners in the buffers
  /// (the buffers outlive the frame; last_fits_ does not).
  bool afterPass(const Lattice& coarse, const std::vector<Plane>& planes) const
  {
    return !last_fits_.empty() && last_fits_.size() == planes.size() &&
           buffersFor(coarse).owner.size() == coarse.disparity.total();
  }

  /// The buffers of the passes on \p lattice.
  PassBuffers& buffersFor(const Lattice& lattice) const
  {
    return lattice.stride == 1 ? full_buffers_ : coarse_buffers_;
  }

  PassBuffers& coarse_buffers_;
  PassBuffers& full_buffers_;
  std::vector<GateEstimate> gates_;
  std::vector<PlaneFit> last_fits_;  ///< the last refit pass's fits, for mergeCoplanar()
};

}  // namespace

/// What extract() keeps from one call to the next: its full-frame buffers. Allocated afresh for every frame they
/// cost more in page faults than the stage's work (docs/benchmarks.md).
struct PlaneCandidateExtractor::Workspace
{
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;  ///< extract(disparity)'s (u, v, -D) cloud
  Lattice lattice, coarse;
  PassBuffers coarse_buffers, full_buffers;
  std::vector<char> taken;  ///< unsupportedPixels()'s
};

PlaneCandidateExtractor::PlaneCandidateExtractor() : PlaneCandidateExtractor(Options()) {}

PlaneCandidateExtractor::PlaneCandidateExtractor(const Options& options)
    : options_(options), workspace_(std::make_unique<Workspace>())
{
}

PlaneCandidateExtractor::~PlaneCandidateExtractor() = default;

PlaneCandidateExtractor::PlaneCandidateExtractor(const PlaneCandidateExtractor& other)
    : PlaneCandidateExtractor(other.options_)
{
}

PlaneCandidateExtractor& PlaneCandidateExtractor::operator=(const PlaneCandidateExtractor& other)
{
  options_ = other.options_;  // the buffers stay this one's
  return *this;
}

PlaneCandidateExtractor::PlaneCandidateExtractor(PlaneCandidateExtractor&&) noexcept = default;
PlaneCandidateExtractor& PlaneCandidateExtractor::operator=(PlaneCandidateExtractor&&) noexcept = default;

PlaneCandidates PlaneCandidateExtractor::extract(const cv::Mat& disparity_px,
                                                 const std::optional<StereoCalibration>& calibration)
{
  options_.validate();
  Workspace& workspace = this->workspace();
  if (!workspace.cloud)
    workspace.cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  uvdCloudFromDisparity(disparity_px, options_.depth_scale, *workspace.cloud);
  return extract(workspace.cloud, calibration, workspace);
}

PlaneCandidates PlaneCandidateExtractor::extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                                                 const std::optional<StereoCalibration>& calibration)
{
  options_.validate();
  return extract(uvd_cloud, calibration, workspace());
}

PlaneCandidateExtractor::Workspace& PlaneCandidateExtractor::workspace()
{
  if (!workspace_)  // moved from
    workspace_ = std::make_unique<Workspace>();
  return *workspace_;
}

/// Both public overloads, on options they have validated.
PlaneCandidates PlaneCandidateExtractor::extract(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& uvd_cloud,
                                                 const std::optional<StereoCalibration>& calibration,
                                                 Workspace& workspace) const
{
  if (calibration)
    calibration->validate();
  if (!uvd_cloud || uvd_cloud->empty() || !uvd_cloud->isOrganized())
    throw InputError("PlaneCandidateExtractor: the (u, v, -D) cloud must be organised and non-empty");

  PlaneCandidates result;
  result.threshold_px = options_.thresholdPx();
  result.frame_size = cv::Size(static_cast<int>(uvd_cloud->width), static_cast<int>(uvd_cloud->height));

  auto start = Clock::now();
  makeLattice(*uvd_cloud, options_.depth_scale, options_.refit ? options_.smoothing_px : 0, workspace.lattice);
  workspace.lattice.subsample(kCoarseStride, workspace.coarse);
  const Lattice& lattice = workspace.lattice;
  const Lattice& coarse = workspace.coarse;
  result.refit_ms += msSince(start);

  std::vector<Plane> planes;
  std::vector<pcl::Indices> consensus, support;
  Refitter refitter(options_, workspace.coarse_buffers, workspace.full_buffers);
  pcl::IndicesPtr pixels;  // null: every pixel
  for (int round = 0; round < options_.rounds; ++round) {
    // Later rounds look again at what no candidate explains: a facade whose samples RANSAC had merged with clutter
    // into a poor candidate, which the refit then shed.
    // The coarse lattice is enough to find them; it holds a quarter of the pixels, hence the factor.
    if (round > 0) {
      refitter.support(coarse, planes, support);
      pixels = unsupportedPixels(coarse, support, workspace.taken);
      if (pixels->size() * kCoarseStride * kCoarseStride < options_.minUnsupportedPx(uvd_cloud->size()))
        break;
    }
    const int room = options_.max_planes - static_cast<int>(planes.size());
    RansacRound found = ransacRound(uvd_cloud, pixels, options_, options_.seed + static_cast<unsigned>(round), room);
    // Each round's samples come sorted (ValidPointSampler), so the union stays sorted by merging.
    const auto merged = static_cast<std::ptrdiff_t>(result.samples.size());
    result.samples.insert(result.samples.end(), found.samples.begin(), found.samples.end());
    std::inplace_merge(result.samples.begin(), result.samples.begin() + merged, result.samples.end());
    result.usable_samples += found.usable;
    result.clustered_samples += found.clustered;
    result.stop = found.stop;
    result.sample_ms += found.sample_ms;
    result.normals_ms += found.normals_ms;
    result.ransac_ms += found.ransac_ms;
    if (found.planes.empty())
      break;
    planes.insert(planes.end(), found.planes.begin(), found.planes.end());
    consensus.insert(consensus.end(), found.consensus.begin(), found.consensus.end());
    start = Clock::now();
    refitter.refit(coarse, planes);
    result.refit_ms += msSince(start);
    if (static_cast<int>(planes.size()) >= options_.max_planes)
      break;
  }
  start = Clock::now();
  // Candidates that are two planes are split, and those that are one plane merged, once the rounds are over; then
  // the refit passes go on from there.
  const bool split = refitter.splitCompound(coarse, planes, consensus, lattice);
  if (refitter.mergeCoplanar(coarse, planes, consensus) || split)
    refitter.passes(coarse, planes);
  // A split that a few stray pixels caused (a strip of wall at the foot of the ground's band) leaves two halves of
  // one plane once the passes have shed them: those merge back.
  if (split && refitter.mergeCoplanar(coarse, planes, consensus))
    refitter.passes(coarse, planes);
  // With resplit, a candidate that grew over two facades during those passes (a facade and the far one beside it,
  // joined at their corner) is split once more, its halves settled by passes and merged back where they are one.
  // Without a calibration every candidate is tested: verticality needs the camera's intrinsics.
  const bool gated = calibration && options_.resplit_max_tilt_deg < 90.0;
  if (options_.resplit &&
      refitter.splitCompound(coarse, planes, consensus, lattice, gated ? calibration : std::nullopt)) {
    refitter.passes(coarse, planes);
    if (refitter.mergeCoplanar(coarse, planes, consensus))
      refitter.passes(coarse, planes);
  }
  // Each candidate's final fit leaves out the strips where it and another candidate shared pixels by their noise.
  std::vector<pcl::Indices> left_out;
  const std::vector<PlaneFit> fits =
      refitter.fitOutsideStrips(lattice, planes, refitter.support(lattice, planes, support), left_out);
  result.refit_ms += msSince(start);
  result.samples.erase(std::unique(result.samples.begin(), result.samples.end()), result.samples.end());

  for (std::size_t k = 0; k < planes.size(); ++k) {
    // A candidate that explains almost nothing once the others have their pixels is noise, not a facade.
    if (support[k].size() < options_.minSupportPx(uvd_cloud->size()))
      continue;
    PlaneCandidate candidate;
    candidate.id = static_cast<int>(result.planes.size()) + 1;
    candidate.plane = planes[k];
    candidate.sample_inliers.indices = std::move(consensus[k]);
    candidate.support.indices = std::move(support[k]);
    candidate.fit_left_out.indices = std::move(left_out[k]);
    // With the refit, the plane is the least-squares fit of its full-resolution support, the fit the covariance
    // describes (the passes before ran on the coarse lattice, a quarter of the pixels: keeping their plane beside
    // this covariance would understate its spread fourfold). Under `paper` the plane stays RANSAC's; the
    // covariance still describes a least-squares fit of its support.
    Plane support_fit;
    if (fits[k].solve(support_fit, candidate.covariance, candidate.residual_rms_px)) {
      // The support is the pixels within the threshold of the plane: a least-squares covariance of them alone
      // would describe a spread the threshold cut short (1.3× too narrow in σ for a facade at 30 m, plane_fit.h).
      candidate.covariance *= bandLimitedCovarianceFactor(candidate.residual_rms_px, options_.thresholdPx());
      if (options_.refit)
        candidate.plane = support_fit;
    }
    result.planes.push_back(std::move(candidate));
  }
  return result;
}

cv::Mat supportLabels(const PlaneCandidates& candidates)
{
  cv::Mat labels(candidates.frame_size, CV_16UC1, cv::Scalar(0));
  auto* out = labels.ptr<std::uint16_t>();
  for (const auto& candidate : candidates.planes)
    for (const auto i : candidate.support.indices)
      out[i] = static_cast<std::uint16_t>(candidate.id);
  return labels;
}

}  // namespace facade
