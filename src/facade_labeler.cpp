#include "facade/facade_labeler.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <optional>
#include <string>

#include "facade/errors.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::Clock;
using detail::msSince;

// E_p of Eq. 19 is capped here before the exponential. Any E_p >= 1 already costs more than label 0 on a building
// pixel (exp(b_s) = e) and on a background pixel (exp(0) = 1), so the cap changes no choice the data term makes; it
// keeps exp() finite for planes extrapolated far from where they were found, and the quantised costs fine.
constexpr double kMaxPlaneEnergy = 4.0;
// A refitted plane that moved less than this (pixels of disparity, anywhere in the frame) is the same plane.
constexpr double kRefitStillPx = 1e-3;

/// A GraphCutMrf of the given shape in the buffers of \p slot's, if it holds one.
GraphCutMrf& mrfIn(std::optional<GraphCutMrf>& slot, int width, int height, int labels)
{
  if (slot)
    slot->reset(width, height, labels);
  else
    slot.emplace(width, height, labels);
  return *slot;
}

/// The quantile q of the valid disparities (q = 1: the maximum); 1 when there are none.
double disparityQuantile(const cv::Mat& disparity, double q, std::vector<float>& valid)
{
  valid.clear();
  for (int v = 0; v < disparity.rows; ++v) {
    const float* row = disparity.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u)
      if (isValidDisparity(row[u]))
        valid.push_back(row[u]);
  }
  if (valid.empty())
    return 1.0;
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(valid.size()))) - (q > 0.0 ? 1 : 0);
  const auto nth = valid.begin() + static_cast<std::ptrdiff_t>(std::min(k, valid.size() - 1));
  std::nth_element(valid.begin(), nth, valid.end());
  return std::max(static_cast<double>(*nth), 1e-6);
}

/// exp(e) for e in [0, kMaxPlaneEnergy], tabulated with linear interpolation (relative error below 1e-8): the
/// high-level data costs need one per pixel and label, millions per frame, and the library exp() would be most of
/// the stage's time.
class ExpTable
{
public:
  ExpTable() : values_(kEntries + 2)
  {
    for (std::size_t i = 0; i < values_.size(); ++i)
      values_[i] = std::exp(static_cast<double>(i) * kStep);
  }

  double operator()(double e) const
  {
    const double x = std::clamp(e, 0.0, kMaxPlaneEnergy) / kStep;
    const auto i = static_cast<std::size_t>(x);
    const double t = x - static_cast<double>(i);
    return values_[i] + t * (values_[i + 1] - values_[i]);
  }

private:
  static constexpr std::size_t kEntries = 1 << 14;
  static constexpr double kStep = kMaxPlaneEnergy / kEntries;
  std::vector<double> values_;
};

/// The high-level energy of one frame: data costs of Eqs. 19-20 and the Potts weight, for any labelling.
class HighLevelEnergy
{
public:
  HighLevelEnergy(const cv::Mat& disparity, const cv::Mat& building, double max_disparity, double gamma)
      : disparity_(disparity), building_(building), inverse_max_(1.0 / max_disparity), gamma_(gamma)
  {
  }

  /// exp(χ_D E_0(s)) = exp(b_s) where the disparity is valid, 1 where not.
  double noPlaneCost(int u, int v) const
  {
    return noPlaneCostOf(disparity_.at<float>(v, u), building_.at<std::uint8_t>(v, u));
  }

  /// exp(χ_D E_p(s)) = exp(|a'u + b'v + c' - D| / D_max) where the disparity is valid, 1 where not.
  double planeCost(int u, int v, const Plane& plane) const
  {
    return planeCostOf(plane.disparityAt(u, v), disparity_.at<float>(v, u));
  }

  /// A row's stretch of sites [begin, end) that take part in the labelling.
  struct Run
  {
    int v, begin, end;
  };

  /// The runs of active[s] != 0, every whole row when active is empty.
  std::vector<Run> runs(const std::vector<std::uint8_t>& active) const
  {
    std::vector<Run> out;
    const int width = disparity_.cols;
    for (int v = 0; v < disparity_.rows; ++v) {
      if (active.empty()) {
        out.push_back({v, 0, width});
        continue;
      }
      const std::uint8_t* a = active.data() + static_cast<std::size_t>(v) * width;
      for (int u = 0; u < width;) {
        if (a[u] == 0) {
          ++u;
          continue;
        }
        const int begin = u;
        while (u < width && a[u] != 0)
          ++u;
        out.push_back({v, begin, u});
      }
    }
    return out;
  }

  /// costs[s] for every site of \p runs: label 0's where \p plane is null, else the plane's plus
  /// per_neighbour · neighbours[s] (when neighbours is not empty); as noPlaneCost() and planeCost() give them.
  void fillCosts(const Plane* plane, const std::vector<Run>& runs, const std::vector<std::uint8_t>& neighbours,
                 double per_neighbour, const GraphCutMrf::LabelCosts& costs) const
  {
    const std::size_t width = static_cast<std::size_t>(disparity_.cols);
    for (const Run& run : runs) {
      const float* d = disparity_.ptr<float>(run.v);
      const std::uint8_t* b = building_.ptr<std::uint8_t>(run.v);
      double* c = costs.row(run.v);
      if (plane == nullptr) {
        for (int u = run.begin; u < run.end; ++u)
          c[u] = noPlaneCostOf(d[u], b[u]);
        continue;
      }
      for (int u = run.begin; u < run.end; ++u)
        c[u] = planeCostOf(plane->disparityAt(u, run.v), d[u]);
      if (!neighbours.empty()) {
        const std::uint8_t* n = neighbours.data() + static_cast<std::size_t>(run.v) * width;
        for (int u = run.begin; u < run.end; ++u)
          c[u] += per_neighbour * n[u];
      }
    }
  }

  double cost(int u, int v, int label, const std::vector<Plane>& planes) const
  {
    return label == 0 ? noPlaneCost(u, v) : planeCost(u, v, planes[static_cast<std::size_t>(label - 1)]);
  }

  double energy(const cv::Mat& labels, const std::vector<Plane>& planes) const
  {
    double total = 0.0;
    for (int v = 0; v < labels.rows; ++v)
      for (int u = 0; u < labels.cols; ++u) {
        const int l = labels.at<std::uint16_t>(v, u);
        total += cost(u, v, l, planes);
        if (u + 1 < labels.cols && labels.at<std::uint16_t>(v, u + 1) != l)
          total += gamma_;
        if (v + 1 < labels.rows && labels.at<std::uint16_t>(v + 1, u) != l)
          total += gamma_;
      }
    return total;
  }

private:
  static constexpr double kE = 2.718281828459045;

  /// The two costs from a pixel's disparity \p d (and building flag \p b, or the plane's disparity there).
  static double noPlaneCostOf(float d, std::uint8_t b) { return isValidDisparity(d) && b != 0 ? kE : 1.0; }
  double planeCostOf(double at_plane, float d) const
  {
    return isValidDisparity(d) ? exp_(std::abs(at_plane - d) * inverse_max_) : 1.0;
  }

  const cv::Mat& disparity_;
  const cv::Mat& building_;
  double inverse_max_, gamma_;
  const ExpTable& exp_ = table();

  static const ExpTable& table()
  {
    static const ExpTable exps;
    return exps;
  }
};

/// Calls visit(t) for each 4-neighbour t of pixel s = v·width + u of a width × height frame.
template <class Visit>
void forEachNeighbour(int s, int width, int height, Visit&& visit)
{
  const int u = s % width, v = s / width;
  if (u > 0)
    visit(s - 1);
  if (u + 1 < width)
    visit(s + 1);
  if (v > 0)
    visit(s - width);
  if (v + 1 < height)
    visit(s + width);
}

/// A 4-connected region of building pixels left out of the joint MRF (no disparity there).
struct InvalidRegion
{
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;  ///< its bounding box, half-open at u1, v1
  bool touches_border = false;         ///< some pixel of it lies on the frame's border
  int border_edges = 0;                ///< edges from it to pixels outside it
  int fill_edges = 0;                  ///< of them, those to pixels with the fill label
  /// The labels across its border (with the fill label), in the order its MRF expands them: the fill label (where
  /// the region starts), then by their edges on the border, fewest first (ties: the lower label).
  std::vector<int> border_labels;
};

/// Gives each region of building pixels left out of the MRF (\p active 0) the one label that costs its border least
/// under the Potts term: the most frequent label across the edges from the region to the pixels the MRF labelled
/// and to the background (label 0; ties: the lowest label). A region that touches neither keeps 0.
///
/// Also gives, for the MRF over each region, each pixel's region (\p region_of, -1 outside them) and the regions.
void fillInvalidRegions(cv::Mat& labels, const cv::Mat& building_mask, const std::vector<std::uint8_t>& active,
                        int label_count, std::vector<int>& region, std::vector<int>& votes, std::vector<int>& region_of,
                        std::vector<InvalidRegion>& regions)
{
  const int width = labels.cols, height = labels.rows;
  auto* label = labels.ptr<std::uint16_t>();
  const std::uint8_t* building = building_mask.ptr<std::uint8_t>();
  const auto inRegions = [&](int t) { return building[t] != 0 && active[static_cast<std::size_t>(t)] == 0; };
  region_of.assign(active.size(), -1);
  regions.clear();
  votes.assign(static_cast<std::size_t>(label_count), 0);
  for (int first = 0; first < width * height; ++first) {
    if (!inRegions(first) || region_of[static_cast<std::size_t>(first)] >= 0)
      continue;
    // One region, breadth first, counting the labels across its border.
    const int r = static_cast<int>(regions.size());
    InvalidRegion& current = regions.emplace_back();
    current.u0 = current.u1 = first % width;
    current.v0 = current.v1 = first / width;
    region.assign(1, first);
    region_of[static_cast<std::size_t>(first)] = r;
    for (std::size_t head = 0; head < region.size(); ++head) {
      const int s = region[head];
      current.u0 = std::min(current.u0, s % width);
      current.u1 = std::max(current.u1, s % width);
      current.v1 = std::max(current.v1, s / width);  // breadth first from the first in row order: v0 is the least
      const int su = s % width, sv = s / width;
      current.touches_border = current.touches_border || su == 0 || sv == 0 || su == width - 1 || sv == height - 1;
      forEachNeighbour(s, width, height, [&](int t) {
        if (!inRegions(t)) {
          ++current.border_edges;
          ++votes[label[t]];  // a background pixel: label 0
        } else if (region_of[static_cast<std::size_t>(t)] < 0) {
          region_of[static_cast<std::size_t>(t)] = r;
          region.push_back(t);
        }
      });
    }
    ++current.u1;
    ++current.v1;
    const auto best = std::max_element(votes.begin(), votes.end());  // the first of the largest
    const auto fill = static_cast<std::uint16_t>(*best > 0 ? best - votes.begin() : 0);
    current.fill_edges = *best;
    for (const int s : region)
      label[s] = fill;
    for (int l = 0; l < label_count; ++l)
      if (votes[static_cast<std::size_t>(l)] > 0 && l != fill)
        current.border_labels.push_back(l);
    std::stable_sort(current.border_labels.begin(), current.border_labels.end(), [&](int a, int b) {
      return votes[static_cast<std::size_t>(a)] < votes[static_cast<std::size_t>(b)];
    });
    current.border_labels.insert(current.border_labels.begin(), fill);
    std::fill(votes.begin(), votes.end(), 0);
  }
}

/// Minimises the high-level energy over one region of \p regions with every other pixel fixed at its label in
/// \p labels, which it updates. On the region every label costs the same (no disparity), so the data cost of a label
/// there is γ per fixed neighbour with another label. Only the region's border labels are offered: any other can
/// only lengthen the borders, so it is never the better choice. The MRF is the region's bounding box, with only
/// its pixels active, so that its buffers and cuts are the region's size, not the frame's.
void labelInvalidRegion(cv::Mat& labels, const std::vector<int>& region_of, int index, const InvalidRegion& region,
                        double gamma, int max_cycles, std::optional<GraphCutMrf>& slot,
                        std::vector<std::uint8_t>& inside, std::vector<int>& start)
{
  const int width = labels.cols, height = labels.rows;
  const int box_width = region.u1 - region.u0, box_height = region.v1 - region.v0;
  const std::vector<int>& offered = region.border_labels;
  const int local_labels = static_cast<int>(offered.size());
  auto* label_at = labels.ptr<std::uint16_t>();
  GraphCutMrf& mrf = mrfIn(slot, box_width, box_height, local_labels);
  mrf.setSmoothness(gamma);
  const std::size_t box_sites = static_cast<std::size_t>(box_width) * box_height;
  inside.assign(box_sites, 0);
  start.assign(box_sites, -1);
  std::vector<GraphCutMrf::LabelCosts> costs;
  costs.reserve(offered.size());
  for (int k = 0; k < local_labels; ++k)
    costs.push_back(mrf.dataCosts(k));
  for (int v = region.v0; v < region.v1; ++v)
    for (int u = region.u0; u < region.u1; ++u) {
      const int s = v * width + u;
      if (region_of[static_cast<std::size_t>(s)] != index)
        continue;
      const std::size_t b = static_cast<std::size_t>(v - region.v0) * box_width + (u - region.u0);
      inside[b] = 1;
      start[b] = static_cast<int>(std::find(offered.begin(), offered.end(), int{label_at[s]}) - offered.begin());
      forEachNeighbour(s, width, height, [&](int t) {
        if (region_of[static_cast<std::size_t>(t)] >= 0)
          return;  // in the region (regions never touch: they are 4-connected components)
        for (int k = 0; k < local_labels; ++k)
          if (offered[static_cast<std::size_t>(k)] != label_at[t])
            costs[static_cast<std::size_t>(k)][b] += gamma;
      });
    }
  mrf.setActiveMask(inside);
  mrf.setInitialLabels(start);
  mrf.solve(max_cycles);
  const std::vector<int>& solved = mrf.labels();
  for (int v = region.v0; v < region.v1; ++v)
    for (int u = region.u0; u < region.u1; ++u)
      if (const std::size_t b = static_cast<std::size_t>(v - region.v0) * box_width + (u - region.u0); inside[b])
        label_at[v * width + u] = static_cast<std::uint16_t>(offered[static_cast<std::size_t>(solved[b])]);
}

/// The sites of the high-level MRF: with \p fixed_background only the building pixels (\p active; with
/// \p invalid_after also only those with a valid disparity, the others labelled after it), each with its count of
/// background neighbours, whose Potts terms become unary costs on the plane labels. Without: every site (active
/// and background_neighbours empty).
void highLevelSites(const cv::Mat& disparity_px, const cv::Mat& building_mask, bool fixed_background,
                    bool invalid_after, std::vector<std::uint8_t>& active,
                    std::vector<std::uint8_t>& background_neighbours)
{
  const int width = disparity_px.cols, height = disparity_px.rows;
  const std::size_t sites = static_cast<std::size_t>(width) * height;
  active.clear();
  background_neighbours.clear();
  if (!fixed_background)
    return;
  active.resize(sites);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      active[static_cast<std::size_t>(v) * width + u] =
          building_mask.at<std::uint8_t>(v, u) != 0 &&
                  (!invalid_after || isValidDisparity(disparity_px.at<float>(v, u)))
              ? 1
              : 0;
  background_neighbours.assign(sites, 0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      if (active[static_cast<std::size_t>(v) * width + u] != 0)
        forEachNeighbour(v * width + u, width, height, [&](int t) {
          background_neighbours[static_cast<std::size_t>(v) * width + u] += building_mask.ptr<std::uint8_t>()[t] == 0;
        });
}

/// Refits each plane to its labelled pixels (\p labels: k = planes[k - 1]) with a valid disparity within \p band_px
/// of it: the labels say which facade a pixel belongs to, the band keeps out what smoothing attached to it (an
/// awning, a window recess). A plane with too few such pixels stays. \p used[k]: plane k holds some label. Returns
/// how far the planes moved, in pixels of disparity at the frame's corners (where a plane's change is largest).
double refitPlanes(const cv::Mat& disparity_px, const cv::Mat& labels, double band_px, std::vector<Plane>& planes,
                   std::vector<std::uint8_t>& used)
{
  const int width = labels.cols, height = labels.rows;
  std::vector<PlaneFit> fits(planes.size());
  used.assign(planes.size(), 0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const int l = labels.at<std::uint16_t>(v, u);
      if (l == 0)
        continue;
      used[static_cast<std::size_t>(l - 1)] = 1;
      const float d = disparity_px.at<float>(v, u);
      if (isValidDisparity(d) && planes[static_cast<std::size_t>(l - 1)].residualPx(u, v, d) < band_px)
        fits[static_cast<std::size_t>(l - 1)].add(u, v, d);
    }
  double moved_px = 0.0;
  for (std::size_t k = 0; k < fits.size(); ++k) {
    Plane refitted;
    if (!fits[k].solve(refitted))
      continue;
    for (const auto& [u, v] : {std::pair<int, int>{0, 0}, {width - 1, 0}, {0, height - 1}, {width - 1, height - 1}})
      moved_px = std::max(moved_px, std::abs(refitted.disparityAt(u, v) - planes[k].disparityAt(u, v)));
    planes[k] = refitted;
  }
  return moved_px;
}

/// Only a hole inside one facade keeps that facade's label: a region of building pixels without a disparity that
/// touches the frame's border, or whose border is less than \p border_share one facade's, gets label 0.
void clearUnenclosedHoles(const std::vector<InvalidRegion>& regions, const std::vector<int>& region_of,
                          double border_share, cv::Mat& labels)
{
  const int width = labels.cols;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const InvalidRegion& region = regions[r];
    const bool enclosed =
        !region.touches_border && region.border_edges > 0 && region.fill_edges >= border_share * region.border_edges;
    if (enclosed)
      continue;
    for (int v = region.v0; v < region.v1; ++v)
      for (int u = region.u0; u < region.u1; ++u)
        if (region_of[static_cast<std::size_t>(v) * width + u] == static_cast<int>(r))
          labels.at<std::uint16_t>(v, u) = 0;
  }
}

}  // namespace

void FacadeLabeler::Options::validate() const
{
  const auto fail = [](const std::string& what) { throw InputError("FacadeLabeler options: " + what); };
  if (!(gamma_mid >= 0.0) || !std::isfinite(gamma_mid))
    fail("gamma_mid must be finite and >= 0");
  if (!(gamma_high >= 0.0) || !std::isfinite(gamma_high))
    fail("gamma_high must be finite and >= 0");
  if (smoothness_reference_width_px < 0)
    fail("smoothness_reference_width_px must be >= 0 (0: off)");
  if (!(max_disparity_quantile > 0.0 && max_disparity_quantile <= 1.0))
    fail("max_disparity_quantile must be in (0, 1]");
  if (refit_iterations < 0)
    fail("refit_iterations must be >= 0");
  if (!(refit_inlier_px > 0.0) || !std::isfinite(refit_inlier_px))
    fail("refit_inlier_px must be finite and > 0");
  if (!(plane_label_cost >= 0.0) || !std::isfinite(plane_label_cost))
    fail("plane_label_cost must be finite and >= 0");
  if (max_cycles < 1)
    fail("max_cycles must be >= 1");
  if (cycles_before_refit < 0)
    fail("cycles_before_refit must be >= 0");
  if (fill_invalid_regions && !planes_on_building_only)
    fail("fill_invalid_regions needs planes_on_building_only (the background is then fixed at label 0)");
  if (enclosed_holes_only && !fill_invalid_regions)
    fail("enclosed_holes_only needs fill_invalid_regions");
  if (!(hole_border_share > 0.0 && hole_border_share <= 1.0))
    fail("hole_border_share must be in (0, 1]");
  if (!(plane_residual_scale_px >= 0.0) || !std::isfinite(plane_residual_scale_px))
    fail("plane_residual_scale_px must be finite and >= 0");
}

struct FacadeLabeler::Workspace
{
  // One MRF for both levels (the mid level's labels are copied out before the high level resets it): one set of
  // max-flow buffers, the larger level's, instead of one per level.
  std::optional<GraphCutMrf> mrf;
  std::vector<float> valid_disparities;
  std::vector<std::uint8_t> active, background_neighbours;
  std::vector<int> previous, start;
  std::vector<int> region, votes, region_of;  // fillInvalidRegions()'s
  std::vector<InvalidRegion> regions;
  std::optional<GraphCutMrf> region_mrf;  // labelInvalidRegion()'s
  std::vector<std::uint8_t> inside;
};

FacadeLabeler::FacadeLabeler() : FacadeLabeler(Options()) {}

FacadeLabeler::FacadeLabeler(const Options& options) : options_(options), workspace_(std::make_unique<Workspace>()) {}

FacadeLabeler::~FacadeLabeler() = default;

FacadeLabeler::FacadeLabeler(const FacadeLabeler& other) : FacadeLabeler(other.options_) {}

FacadeLabeler& FacadeLabeler::operator=(const FacadeLabeler& other)
{
  options_ = other.options_;  // the buffers stay this one's
  return *this;
}

FacadeLabeler::FacadeLabeler(FacadeLabeler&&) noexcept = default;
FacadeLabeler& FacadeLabeler::operator=(FacadeLabeler&&) noexcept = default;

FacadeLabeler::Workspace& FacadeLabeler::workspace()
{
  if (!workspace_)  // moved from
    workspace_ = std::make_unique<Workspace>();
  return *workspace_;
}

FacadeLabeler::Options FacadeLabeler::Options::paper()
{
  return Options();
}

FacadeLabeler::Options FacadeLabeler::Options::defaults()
{
  Options options;
  // Each difference from paper() is measured in docs/facade_labeling.md.
  options.gamma_mid = 1.0;
  options.gamma_high = 0.4;  // at 500 px: 1 (the paper's) at 1242
  options.smoothness_reference_width_px = 500;
  options.enclosed_holes_only = true;
  options.hole_border_share = 0.9;
  options.plane_residual_scale_px = 1.5;
  options.max_disparity_quantile = 0.99;
  options.planes_on_building_only = true;
  options.fill_invalid_regions = true;
  options.refit_iterations = 2;
  options.refit_inlier_px = 0.5;
  options.cycles_before_refit = 1;
  options.drop_unused_planes = true;
  options.plane_label_cost = 0.0;
  return options;
}

void checkProbabilityMap(const cv::Mat& probability)
{
  if (probability.empty() || probability.type() != CV_32FC1)
    throw InputError("FacadeLabeler: the probability map must be a non-empty 1-channel CV_32F image");
  for (int v = 0; v < probability.rows; ++v) {
    const float* row = probability.ptr<float>(v);
    for (int u = 0; u < probability.cols; ++u)
      if (!(row[u] >= 0.0f && row[u] <= 1.0f))
        throw InputError("FacadeLabeler: probability at (" + std::to_string(u) + ", " + std::to_string(v) + ") is " +
                         std::to_string(row[u]) + ", outside [0, 1]");
  }
}

BuildingLabels FacadeLabeler::relabelBuilding(const cv::Mat& probability, const cv::Mat& mask, const cv::Mat& active)
{
  options_.validate();
  checkProbabilityMap(probability);
  if (mask.type() != CV_8UC1 || active.type() != CV_8UC1 || mask.size() != probability.size() ||
      active.size() != probability.size())
    throw InputError("FacadeLabeler::relabelBuilding: expected CV_8UC1 mask and active pixels of the probability "
                     "map's size");
  const auto start = Clock::now();
  const int width = probability.cols, height = probability.rows;
  const double gamma_mid = options_.gammaMid(width);
  const double potts = 2.0 * gamma_mid;
  Workspace* const workspace = &this->workspace();
  GraphCutMrf& mrf = mrfIn(workspace->mrf, width, height, 2);
  std::vector<std::uint8_t> sites(static_cast<std::size_t>(width) * height, 0);
  const GraphCutMrf::LabelCosts background = mrf.dataCosts(0), building = mrf.dataCosts(1);
  for (int v = 0; v < height; ++v) {
    const float* p = probability.ptr<float>(v);
    const std::uint8_t* a = active.ptr<std::uint8_t>(v);
    double* background_row = background.row(v);
    double* building_row = building.row(v);
    for (int u = 0; u < width; ++u) {
      if (!a[u])
        continue;
      sites[static_cast<std::size_t>(v) * width + u] = 1;
      double to_background = p[u], to_building = 1.0 - p[u];
      // An edge to a fixed pixel is cut when this pixel takes the other value.
      const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int nu = u + du[k], nv = v + dv[k];
        if (nu < 0 || nv < 0 || nu >= width || nv >= height || active.at<std::uint8_t>(nv, nu))
          continue;
        (mask.at<std::uint8_t>(nv, nu) ? to_background : to_building) += potts;
      }
      background_row[u] = to_background;
      building_row[u] = to_building;
    }
  }
  mrf.setActiveMask(sites);
  mrf.setSmoothness(potts);
  BuildingLabels result;
  result.summary = mrf.solve(options_.max_cycles);
  result.mask = mask.clone();
  const std::vector<int>& labels = mrf.labels();
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const int l = labels[static_cast<std::size_t>(v) * width + u];
      if (l >= 0)
        result.mask.at<std::uint8_t>(v, u) = l == 1 ? 255 : 0;
    }
  // Eq. 18 of the whole mask: Σ penalties - γ_m Σ_edges x_s x_t.
  double energy = 0.0;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const bool b = result.mask.at<std::uint8_t>(v, u) != 0;
      const float p = probability.at<float>(v, u);
      energy += b ? 1.0 - p : p;
      if (u + 1 < width)
        energy -= gamma_mid * (b == (result.mask.at<std::uint8_t>(v, u + 1) != 0) ? 1.0 : -1.0);
      if (v + 1 < height)
        energy -= gamma_mid * (b == (result.mask.at<std::uint8_t>(v + 1, u) != 0) ? 1.0 : -1.0);
    }
  result.energy = energy;
  result.ms = msSince(start);
  return result;
}

BuildingLabels FacadeLabeler::labelBuilding(const cv::Mat& probability)
{
  options_.validate();
  checkProbabilityMap(probability);
  const auto start = Clock::now();
  const int width = probability.cols, height = probability.rows;
  Workspace* const workspace = &this->workspace();
  GraphCutMrf& mrf = mrfIn(workspace->mrf, width, height, 2);
  const GraphCutMrf::LabelCosts background = mrf.dataCosts(0), building = mrf.dataCosts(1);
  for (int v = 0; v < height; ++v) {
    const float* row = probability.ptr<float>(v);
    double* background_row = background.row(v);
    double* building_row = building.row(v);
    for (int u = 0; u < width; ++u) {
      background_row[u] = row[u];      // x_s = -1 (b_s = 0): penalty p(s)
      building_row[u] = 1.0 - row[u];  // x_s = +1 (b_s = 1): penalty 1 - p(s)
    }
  }
  // -γ_m x_s x_t is -γ_m on an uncut edge and +γ_m on a cut one: a Potts weight of 2γ_m and a constant.
  const double gamma_mid = options_.gammaMid(width);
  mrf.setSmoothness(2.0 * gamma_mid);
  BuildingLabels result;
  result.summary = mrf.solve(options_.max_cycles);
  const double edges = static_cast<double>(width - 1) * height + static_cast<double>(width) * (height - 1);
  result.energy = result.summary.energy - gamma_mid * edges;
  result.mask = cv::Mat(height, width, CV_8UC1);
  const std::vector<int>& labels = mrf.labels();
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      result.mask.at<std::uint8_t>(v, u) = labels[static_cast<std::size_t>(v) * width + u] == 1 ? 255 : 0;
  result.ms = msSince(start);
  return result;
}

FacadeLabels FacadeLabeler::labelFacades(const cv::Mat& disparity_px, const cv::Mat& building_mask,
                                         const std::vector<Plane>& planes)
{
  options_.validate();
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError(
        "FacadeLabeler: the disparity map must be a non-empty 1-channel CV_32F image (pixels, NaN invalid)");
  if (building_mask.type() != CV_8UC1 || building_mask.size() != disparity_px.size())
    throw InputError("FacadeLabeler: the building mask must be CV_8UC1 of the disparity map's size " +
                     std::to_string(disparity_px.cols) + "x" + std::to_string(disparity_px.rows));
  for (const Plane& plane : planes)
    if (!plane.coefficients().allFinite())
      throw InputError("FacadeLabeler: a candidate plane has non-finite coefficients");
  if (planes.size() >= 65535)
    throw InputError("FacadeLabeler: at most 65534 candidate planes (16-bit labels)");

  const auto start = Clock::now();
  const int width = disparity_px.cols, height = disparity_px.rows;
  const std::size_t sites = static_cast<std::size_t>(width) * height;
  Workspace* const workspace = &this->workspace();
  const double max_disparity =
      disparityQuantile(disparity_px, options_.max_disparity_quantile, workspace->valid_disparities);
  const HighLevelEnergy energy(
      disparity_px, building_mask,
      options_.plane_residual_scale_px > 0.0 ? options_.plane_residual_scale_px : max_disparity,
      options_.gammaHigh(width));

  FacadeLabels result;
  result.planes = planes;
  result.labels = cv::Mat(height, width, CV_16UC1, cv::Scalar(0));
  result.pixels.assign(planes.size(), 0);
  if (planes.empty()) {
    result.energy = energy.energy(result.labels, result.planes);
    result.ms = msSince(start);
    return result;
  }

  // Under planes_on_building_only the background is fixed at label 0 and left out of the MRF; the Potts term of a
  // building pixel with a background neighbour becomes a unary cost γ_h on every plane label, so the energy
  // minimised is still the whole frame's.
  const bool fixed_background = options_.planes_on_building_only;
  std::vector<std::uint8_t>& active = workspace->active;
  std::vector<std::uint8_t>& background_neighbours = workspace->background_neighbours;
  highLevelSites(disparity_px, building_mask, fixed_background, options_.fill_invalid_regions, active,
                 background_neighbours);
  const std::vector<HighLevelEnergy::Run> runs = energy.runs(active);  // the sites the MRF labels

  // offered[k - 1]: the plane (index into result.planes) that MRF label k stands for in this labelling.
  std::vector<std::size_t> offered(planes.size());
  std::iota(offered.begin(), offered.end(), std::size_t{0});
  // The last labelling's labels, as plane index + 1 (0: no plane, -1: inactive).
  std::vector<int>& previous = workspace->previous;
  previous.clear();
  for (int round = 0;; ++round) {
    // One MRF (and one set of max-flow buffers) for every labelling and frame: reset() keeps its memory.
    const int labels = static_cast<int>(offered.size()) + 1;
    GraphCutMrf& mrf = mrfIn(workspace->mrf, width, height, labels);
    if (fixed_background)
      mrf.setActiveMask(active);
    mrf.setSmoothness(options_.gammaHigh(width));
    for (int l = 1; l < labels; ++l)
      mrf.setLabelCost(l, options_.plane_label_cost);
    for (int l = 0; l < labels; ++l) {
      const Plane* plane = l == 0 ? nullptr : &result.planes[offered[static_cast<std::size_t>(l - 1)]];
      // Straight into the MRF's own array: no W·H·L array on this side, no copy.
      energy.fillCosts(plane, runs, background_neighbours, options_.gammaHigh(width), mrf.dataCosts(l));
    }
    if (!previous.empty()) {
      std::vector<int> label_of(planes.size() + 1, 0);  // plane index + 1 → MRF label
      for (std::size_t k = 0; k < offered.size(); ++k)
        label_of[offered[k] + 1] = static_cast<int>(k) + 1;
      std::vector<int>& start = workspace->start;
      start.resize(previous.size());
      std::transform(previous.begin(), previous.end(), start.begin(),
                     [&](int p) { return p < 0 ? -1 : label_of[static_cast<std::size_t>(p)]; });
      mrf.setInitialLabels(start);
    }
    // A labelling that a refit and another labelling follow needs no convergence: the next one starts from it.
    const bool more_rounds = round + 1 < options_.refit_iterations;
    const int cycles =
        more_rounds && options_.cycles_before_refit > 0 ? options_.cycles_before_refit : options_.max_cycles;
    result.summary = mrf.solve(cycles);
    ++result.labellings;
    const std::vector<int>& mrf_labels = mrf.labels();
    previous.resize(sites);
    for (int v = 0; v < height; ++v) {
      std::uint16_t* row = result.labels.ptr<std::uint16_t>(v);
      for (int u = 0; u < width; ++u) {
        const std::size_t s = static_cast<std::size_t>(v) * width + u;
        const int l = mrf_labels[s];
        previous[s] = l <= 0 ? l : static_cast<int>(offered[static_cast<std::size_t>(l - 1)]) + 1;
        row[u] = static_cast<std::uint16_t>(std::max(previous[s], 0));
      }
    }
    if (options_.refit_iterations == 0)
      break;

    // The last refit is not followed by a labelling: the planes returned are those of the labels returned.
    std::vector<std::uint8_t> used;
    const double moved_px = refitPlanes(disparity_px, result.labels, options_.refit_inlier_px, result.planes, used);
    if (!more_rounds || (moved_px < kRefitStillPx && result.summary.converged))
      break;
    if (options_.drop_unused_planes) {
      offered.clear();
      for (std::size_t k = 0; k < used.size(); ++k)
        if (used[k])
          offered.push_back(k);
      if (offered.empty())
        break;  // every pixel without a plane: no plane left to offer
    }
  }

  if (options_.fill_invalid_regions) {
    // Each region of building pixels without a disparity starts from its border's label, then the high-level
    // energy is minimised over each region alone with every other pixel fixed at its label. The regions do not
    // touch, so their MRFs are independent. A region with one border label keeps it: no labelling costs less. No
    // label costs: every label left is used on the fixed pixels already.
    fillInvalidRegions(result.labels, building_mask, active, static_cast<int>(planes.size()) + 1, workspace->region,
                       workspace->votes, workspace->region_of, workspace->regions);
    if (options_.enclosed_holes_only)
      clearUnenclosedHoles(workspace->regions, workspace->region_of, options_.hole_border_share, result.labels);
    for (std::size_t r = 0; r < workspace->regions.size() && !options_.enclosed_holes_only; ++r)
      if (workspace->regions[r].border_labels.size() > 1)
        labelInvalidRegion(result.labels, workspace->region_of, static_cast<int>(r), workspace->regions[r],
                           options_.gammaHigh(width), options_.max_cycles, workspace->region_mrf, workspace->inside,
                           workspace->start);
  }
  result.fits.assign(planes.size(), PlaneFit());
  for (int v = 0; v < height; ++v) {
    const std::uint16_t* label = result.labels.ptr<std::uint16_t>(v);
    const float* d = disparity_px.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      if (label[u] == 0)
        continue;
      const auto k = static_cast<std::size_t>(label[u] - 1);
      ++result.pixels[k];
      if (isValidDisparity(d[u]) && result.planes[k].residualPx(u, v, d[u]) < options_.refit_inlier_px)
        result.fits[k].add(u, v, d[u]);
    }
  }
  result.energy = energy.energy(result.labels, result.planes);
  result.ms = msSince(start);
  return result;
}

}  // namespace facade
