#pragma once
// The support pass of PlaneCandidateExtractor (private to libfacade): the lattice the refit sees, the local-mean
// gate, which candidate owns each pixel, each candidate's main regions and the least-squares fit of its support,
// with the per-pixel buffers kept between passes. The SIMD kernels of owner assignment and of the gate are in
// candidate_kernels.cpp; the refit's passes and schedule (split, merge, final fit) in candidate_refit.h.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>
#include <opencv2/core/mat.hpp>

#include "facade/plane.h"
#include "facade/plane_fit.h"

namespace facade::detail {

// The local-mean gate: kGateSigmas robust standard deviations of a candidate's local-mean residuals, never
// tighter than kMinGatePx (a disparity quantisation step is 1/16 px).
constexpr double kGateSigmas = 3.0;
constexpr double kMinGatePx = 0.05;

/// The gate a candidate's local-mean residuals give, kGateSigmas robust standard deviations (1.4826 · median |r|)
/// clamped to [kMinGatePx, threshold], from a histogram of |r|: a gate wider than the threshold is the threshold,
/// so only medians below threshold / (kGateSigmas · 1.4826) need resolving, in kBins bins interpolated linearly
/// (1e-4 px at the default threshold). A selection of the exact median of every pass's residuals cost more than
/// the rest of the pass.
class GateEstimate
{
public:
  explicit GateEstimate(double threshold_px) : bins_(kBins + 1, 0) { reset(threshold_px); }

  /// Empty, for \p threshold_px, keeping its memory.
  void reset(double threshold_px)
  {
    threshold_ = threshold_px;
    range_ = threshold_px / (kGateSigmas * kMadToSigma);
    std::fill(bins_.begin(), bins_.end(), 0);
    total_ = 0;
  }

  /// Adds \p count residuals (the SSE2 kernel two at a time, candidate_kernels.cpp).
  void add(const float* residuals, int count);

  bool empty() const { return total_ == 0; }

  double gate() const
  {
    // The median is the value with half the residuals below it.
    const double half = 0.5 * static_cast<double>(total_);
    double below = 0.0;
    for (std::size_t b = 0; b < kBins; ++b) {
      const double in_bin = static_cast<double>(bins_[b]);
      if (below + in_bin >= half) {
        const double median = (static_cast<double>(b) + (half - below) / in_bin) * range_ / kBins;
        return std::clamp(kGateSigmas * kMadToSigma * median, kMinGatePx, threshold_);
      }
      below += in_bin;
    }
    return threshold_;
  }

private:
  static constexpr double kMadToSigma = 1.4826;
  static constexpr std::size_t kBins = 1024;
  double threshold_, range_;
  std::vector<std::uint32_t> bins_;  ///< kBins bins over [0, range_), then one for the rest
  std::size_t total_ = 0;
};

/// The lattice as the refit sees it: disparity in pixels (NaN invalid) and its local mean over a square window of
/// valid pixels (NaN where fewer than half the window is valid). On a plane the local mean equals the plane at the
/// pixel (the mean of a linear function over a symmetric window), with √(window²) less noise; on bumpy clutter (a
/// tree crown, a car body) it keeps the bump, which the raw residual of one pixel cannot tell from noise.
struct Lattice
{
  cv::Mat disparity;
  cv::Mat local_mean;   ///< empty when smoothing is off
  int stride = 1;       ///< lattice point (x, y) is pixel (stride·x, stride·y)
  int frame_width = 0;  ///< W of the frame, for lattice indices v·W + u

  /// Every stride-th pixel in both directions, into \p sub (its memory stays when its shape does): the refit passes
  /// before the last run on this quarter lattice.
  void subsample(int step, Lattice& sub) const
  {
    sub.stride = stride * step;
    sub.frame_width = frame_width;
    const auto pick = [step](const cv::Mat& full, cv::Mat& out) {
      out.create((full.rows + step - 1) / step, (full.cols + step - 1) / step, full.type());
      for (int y = 0; y < out.rows; ++y) {
        const float* from = full.ptr<float>(y * step);
        float* to = out.ptr<float>(y);
        for (int x = 0; x < out.cols; ++x)
          to[x] = from[x * step];
      }
    };
    pick(disparity, sub.disparity);
    if (local_mean.empty())
      sub.local_mean.release();
    else
      pick(local_mean, sub.local_mean);
  }
};

/// The lattice of \p cloud into \p lattice (its memory stays when the frame's size does).
void makeLattice(const pcl::PointCloud<pcl::PointXYZ>& cloud, double depth_scale, int window_px, Lattice& lattice);

/// The per-pixel arrays of one support pass, kept between passes: allocating them afresh costs page faults that
/// take longer than the pass itself.
struct PassBuffers
{
  std::vector<int> owner;       ///< candidate of each lattice point, -1: none
  std::vector<float> residual;  ///< local-mean residual of each owned point
  struct Run
  {
    int x0, x1, owner;  ///< pixels [x0, x1) of one row, all owned by `owner` (-1 once its region is dropped)
  };
  std::vector<Run> runs;               ///< row by row, left to right
  std::vector<std::size_t> row_begin;  ///< first run of each row, plus the end
  std::vector<int> parent;             ///< union-find over runs
  std::vector<int> region_size;        ///< pixels of each root run's region
};

/// A valid pixel joins the first candidate in \p order whose raw disparity residual is below \p threshold_px and
/// whose local-mean residual is below that candidate's \p gate_px (when the lattice has local means). A pixel goes
/// to one candidate only, and by priority rather than to the nearest plane: two candidates close to the same facade
/// would otherwise split its pixels by the sign of their noise and bias both. The exception is the two halves of a
/// split candidate (\p sibling: the other half of each plane, -1 for none), two surfaces known to differ: a pixel
/// both accept goes to the one nearer its local mean, or the first half would take back what the second explains
/// better. Fills the owner of each pixel (-1: none) and its local-mean residual in \p buffers.
void assignOwners(const Lattice& lattice, const std::vector<Plane>& planes, double threshold_px,
                  const std::vector<double>& gate_px, const std::vector<std::size_t>& order,
                  const std::vector<int>& sibling, PassBuffers& buffers);

/// Keeps, for each candidate, the 4-connected regions of its pixels that hold at least kMinRegionShare of its
/// largest region. A facade is one surface, cut at most into a few large pieces by what stands in front of it;
/// clutter that happens to cross the extended plane elsewhere in the image (a tree crown beside the building)
/// forms a separate, smaller region.
void keepMainRegions(PassBuffers& buffers, int width, std::size_t plane_count);

/// Appends to \p out the frame lattice indices of the points [x0, x1) of a lattice row that starts at frame index
/// \p frame_row, \p stride pixels apart.
void appendRun(pcl::Indices& out, pcl::index_t frame_row, int stride, int x0, int x1);

/// One pass over the lattice: owners, main regions, then a least-squares fit of the raw disparities per plane.
/// Fills the pixels of each plane in \p support and its local-mean residuals into \p gates when asked.
std::vector<PlaneFit> fitSupport(const Lattice& lattice, const std::vector<Plane>& planes, double threshold_px,
                                 const std::vector<double>& gate_px, const std::vector<std::size_t>& order,
                                 const std::vector<int>& sibling, PassBuffers& buffers,
                                 std::vector<pcl::Indices>* support, std::vector<GateEstimate>* gates);

}  // namespace facade::detail
