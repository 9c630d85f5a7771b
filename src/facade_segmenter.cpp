#include "facade/facade_segmenter.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include "facade/errors.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"
#include "segmentation_lattice.h"
#include "stopwatch.h"

namespace facade {

namespace {

using detail::Clock;
using detail::msSince;

}  // namespace

void FacadeSegmenter::Options::validate() const
{
  candidates.validate();
  labeler.validate();
  ground.validate();
  if (!(max_facade_tilt_deg > 0.0 && max_facade_tilt_deg <= 90.0))
    throw InputError("FacadeSegmenter::Options: max_facade_tilt_deg must be in (0, 90]");
  if (!(merge_max_angle_deg >= 0.0 && merge_max_angle_deg <= 90.0))
    throw InputError("FacadeSegmenter::Options: merge_max_angle_deg must be in [0, 90]");
  if (!(merge_max_turn_deg >= 0.0 && merge_max_turn_deg <= 90.0))
    throw InputError("FacadeSegmenter::Options: merge_max_turn_deg must be in [0, 90]");
  if (!(merge_max_extra_rms >= 0.0) || !std::isfinite(merge_max_extra_rms))
    throw InputError("FacadeSegmenter::Options: merge_max_extra_rms must be finite and >= 0");
  if (!(merge_block_px >= 1 && merge_block_px <= 256))
    throw InputError("FacadeSegmenter::Options: merge_block_px must be in [1, 256]");
  if (!(split_min_ratio >= 0.0) || !std::isfinite(split_min_ratio))
    throw InputError("FacadeSegmenter::Options: split_min_ratio must be finite and >= 0");
  if (!(split_min_f >= 0.0) || !std::isfinite(split_min_f))
    throw InputError("FacadeSegmenter::Options: split_min_f must be finite and >= 0");
  if (!(split_band_px > 0.0) || !std::isfinite(split_band_px))
    throw InputError("FacadeSegmenter::Options: split_band_px must be finite and > 0");
  if (!(split_min_share > 0.0 && split_min_share < 0.5))
    throw InputError("FacadeSegmenter::Options: split_min_share must be in (0, 0.5)");
  if (!(split_max_pieces >= 1 && split_max_pieces <= 16))
    throw InputError("FacadeSegmenter::Options: split_max_pieces must be in [1, 16]");
  if (!(classify_level >= 0 && classify_level <= 16))
    throw InputError("FacadeSegmenter::Options: classify_level must be in [0, 16]");
  if (!(grow_band_px > 0.0) || !std::isfinite(grow_band_px))
    throw InputError("FacadeSegmenter::Options: grow_band_px must be finite and > 0");
  if (!(grow_min_probability >= 0.0 && grow_min_probability <= 1.0))
    throw InputError("FacadeSegmenter::Options: grow_min_probability must be in [0, 1]");
  if (!(lattice_step >= 1 && lattice_step <= 8))
    throw InputError("FacadeSegmenter::Options: lattice_step must be in [1, 8]");
}

FacadeSegmenter::Options FacadeSegmenter::Options::paper(double disparity_scale)
{
  Options options;
  options.candidates = PlaneCandidateExtractor::Options::paper(disparity_scale);
  options.labeler = FacadeLabeler::Options::paper();
  return options;
}

FacadeSegmenter::Options FacadeSegmenter::Options::defaults(double disparity_scale)
{
  Options options;
  options.candidates = PlaneCandidateExtractor::Options::defaults(disparity_scale);
  options.labeler = FacadeLabeler::Options::defaults();
  // Each difference from paper() is measured in docs/facade_labeling.md.
  options.max_facade_tilt_deg = 25.0;
  options.merge_coplanar = true;
  options.merge_max_angle_deg = 60.0;
  options.merge_max_turn_deg = 20.0;
  options.merge_max_extra_rms = 20.0;
  options.merge_block_px = 16;
  options.split_creases = true;
  options.split_min_ratio = 0.7;
  options.split_min_f = 40.0;
  options.split_band_px = 1.5;
  options.split_min_share = 0.1;
  options.split_max_pieces = 4;
  return options;
}

FacadeSegmenter::Options FacadeSegmenter::Options::preset(const std::string& name, double disparity_scale)
{
  if (name == "paper")
    return paper(disparity_scale);
  if (name == "default")
    return defaults(disparity_scale);
  throw InputError("unknown preset '" + name + "' (expected paper or default)");
}

namespace {

double strictNumber(const std::string& key, const std::string& text)
{
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || !std::isfinite(value) || text.find_first_of("xXpP") != std::string::npos)
    throw InputError("segmenter setting " + key + ": '" + text + "' is not a number");
  return value;
}

int strictInt(const std::string& key, const std::string& text)
{
  const double value = strictNumber(key, text);
  if (value != std::floor(value) || std::abs(value) > 1e9)
    throw InputError("segmenter setting " + key + ": '" + text + "' is not an integer");
  return static_cast<int>(value);
}

bool strictBool(const std::string& key, const std::string& text)
{
  if (text == "1" || text == "true")
    return true;
  if (text == "0" || text == "false")
    return false;
  throw InputError("segmenter setting " + key + ": '" + text + "' is not true / false / 1 / 0");
}

}  // namespace

void FacadeSegmenter::Options::set(const std::string& key, const std::string& value)
{
  FacadeLabeler::Options& l = labeler;
  if (key == "max_facade_tilt_deg")
    max_facade_tilt_deg = strictNumber(key, value);
  else if (key == "merge_coplanar")
    merge_coplanar = strictBool(key, value);
  else if (key == "merge_max_angle_deg")
    merge_max_angle_deg = strictNumber(key, value);
  else if (key == "merge_max_turn_deg")
    merge_max_turn_deg = strictNumber(key, value);
  else if (key == "merge_max_extra_rms")
    merge_max_extra_rms = strictNumber(key, value);
  else if (key == "merge_block_px")
    merge_block_px = strictInt(key, value);
  else if (key == "split_creases")
    split_creases = strictBool(key, value);
  else if (key == "split_min_ratio")
    split_min_ratio = strictNumber(key, value);
  else if (key == "split_min_f")
    split_min_f = strictNumber(key, value);
  else if (key == "split_band_px")
    split_band_px = strictNumber(key, value);
  else if (key == "split_min_share")
    split_min_share = strictNumber(key, value);
  else if (key == "split_max_pieces")
    split_max_pieces = strictInt(key, value);
  else if (key == "classify_level")
    classify_level = strictInt(key, value);
  else if (key == "min_facade_px")
    min_facade_px = static_cast<std::size_t>(std::max(0, strictInt(key, value)));
  else if (key == "grow_facades")
    grow_facades = strictBool(key, value);
  else if (key == "grow_band_px")
    grow_band_px = strictNumber(key, value);
  else if (key == "grow_min_probability")
    grow_min_probability = strictNumber(key, value);
  else if (key == "lattice_step")
    lattice_step = strictInt(key, value);
  else if (key == "labeler.gamma_mid")
    l.gamma_mid = strictNumber(key, value);
  else if (key == "labeler.gamma_high")
    l.gamma_high = strictNumber(key, value);
  else if (key == "labeler.smoothness_reference_width_px")
    l.smoothness_reference_width_px = strictInt(key, value);
  else if (key == "labeler.max_disparity_quantile")
    l.max_disparity_quantile = strictNumber(key, value);
  else if (key == "labeler.enclosed_holes_only")
    l.enclosed_holes_only = strictBool(key, value);
  else if (key == "labeler.hole_border_share")
    l.hole_border_share = strictNumber(key, value);
  else if (key == "labeler.plane_residual_scale_px")
    l.plane_residual_scale_px = strictNumber(key, value);
  else if (key == "labeler.fill_invalid_regions")
    l.fill_invalid_regions = strictBool(key, value);
  else if (key == "labeler.refit_iterations")
    l.refit_iterations = strictInt(key, value);
  else if (key == "labeler.refit_inlier_px")
    l.refit_inlier_px = strictNumber(key, value);
  else if (key == "labeler.plane_label_cost")
    l.plane_label_cost = strictNumber(key, value);
  else
    throw InputError("unknown segmenter setting '" + key + "' (FacadeSegmenter::Options::set lists them)");
}

FacadeSegmenter::Options FacadeSegmenter::Options::fromSpec(const std::string& spec, double disparity_scale)
{
  const std::size_t open = spec.find('{');
  if (open == std::string::npos)
    return preset(spec, disparity_scale);
  if (spec.back() != '}')
    throw InputError("segmenter spec '" + spec + "': expected PRESET{key=value;...}");
  Options options = preset(spec.substr(0, open), disparity_scale);
  const std::string body = spec.substr(open + 1, spec.size() - open - 2);
  std::size_t start = 0;
  while (start <= body.size()) {
    const std::size_t end = std::min(body.find(';', start), body.size());
    const std::string item = body.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("segmenter spec '" + spec + "': '" + item + "' is not key=value");
    options.set(item.substr(0, eq), item.substr(eq + 1));
    start = end + 1;
  }
  options.validate();
  return options;
}

std::optional<SceneGeometry> FacadeSegmenter::geometryOf(const cv::Mat& disparity_px,
                                                         const std::optional<StereoCalibration>& calibration,
                                                         const std::optional<Eigen::Vector3d>& up) const
{
  if (up && !(up->allFinite() && up->norm() > 0.0))
    throw InputError("FacadeSegmenter: the up direction must be a finite, non-zero vector");
  if (!calibration)
    return std::nullopt;
  calibration->validate();
  return estimateSceneGeometry(disparity_px, *calibration, up, options_.ground);
}

FacadeSegmentation FacadeSegmenter::segment(const cv::Mat& disparity_px, const cv::Mat& probability,
                                            const std::optional<StereoCalibration>& calibration,
                                            const std::optional<Eigen::Vector3d>& up)
{
  options_.validate();
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError(
        "FacadeSegmenter: the disparity map must be a non-empty 1-channel CV_32F image (pixels, NaN invalid)");
  const auto start = Clock::now();
  const std::optional<SceneGeometry> geometry = geometryOf(disparity_px, calibration, up);
  const double ground_ms = msSince(start);
  FacadeSegmentation result = segmentWith(disparity_px, probability, geometry);
  result.timing_ms.insert(result.timing_ms.begin(), {"ground", ground_ms});
  result.timing_ms.back().second = msSince(start);
  return result;
}

FacadeSegmentation FacadeSegmenter::segment(const cv::Mat& image, const cv::Mat& disparity_px,
                                            const BmaClassifier& classifier,
                                            const std::optional<StereoCalibration>& calibration,
                                            const std::optional<Eigen::Vector3d>& up)
{
  options_.validate();
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError(
        "FacadeSegmenter: the disparity map must be a non-empty 1-channel CV_32F image (pixels, NaN invalid)");
  if (classifier.needsGeometry() && !calibration)
    throw InputError(
        "FacadeSegmenter: the classifier's model has geometric features (height, tilt) and needs a "
        "calibration");
  const auto start = Clock::now();
  const std::optional<SceneGeometry> geometry = geometryOf(disparity_px, calibration, up);
  const double ground_ms = msSince(start);
  auto stage = Clock::now();
  const cv::Mat probability = classifier.predict(image, disparity_px, geometry, nullptr, options_.classify_level);
  const double classify_ms = msSince(stage);
  FacadeSegmentation result = segmentWith(disparity_px, probability, geometry);
  result.timing_ms.insert(result.timing_ms.begin(), {{"ground", ground_ms}, {"classify", classify_ms}});
  result.timing_ms.back().second = msSince(start);
  return result;
}

std::size_t growFacades(const cv::Mat& disparity_px, const cv::Mat& probability, const std::vector<Plane>& planes,
                        double band_px, double min_probability, cv::Mat& facades)
{
  if (disparity_px.type() != CV_32FC1 || probability.type() != CV_32FC1 || facades.type() != CV_16UC1 ||
      probability.size() != disparity_px.size() || facades.size() != disparity_px.size())
    throw InputError("growFacades: expected a CV_32F disparity, a CV_32F probability and CV_16U labels of one size");
  const int width = disparity_px.cols, height = disparity_px.rows;
  // Breadth first, one generation at a time, so that no facade outruns another by the order of the queue.
  std::vector<int> frontier, next;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::uint16_t k = facades.at<std::uint16_t>(v, u);
      if (k > planes.size())
        throw InputError("growFacades: label " + std::to_string(k) + " at (" + std::to_string(u) + ", " +
                         std::to_string(v) + ") has no plane");
      if (k != 0)
        frontier.push_back(v * width + u);
    }
  std::vector<int> claimed_in(static_cast<std::size_t>(width) * height, -1);  // the generation that labelled it
  std::size_t grown = 0;
  const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
  for (int generation = 0; !frontier.empty(); ++generation) {
    next.clear();
    for (const int i : frontier) {
      const int u = i % width, v = i / width;
      const std::uint16_t k = facades.at<std::uint16_t>(v, u);
      const Plane& plane = planes[static_cast<std::size_t>(k) - 1];
      for (int n = 0; n < 4; ++n) {
        const int nu = u + du[n], nv = v + dv[n];
        if (nu < 0 || nv < 0 || nu >= width || nv >= height)
          continue;
        const int j = nv * width + nu;
        std::uint16_t& label = facades.at<std::uint16_t>(nv, nu);
        const bool open = label == 0 || (claimed_in[static_cast<std::size_t>(j)] == generation && k < label);
        if (!open)
          continue;
        const float d = disparity_px.at<float>(nv, nu);
        if (!isValidDisparity(d) || !(probability.at<float>(nv, nu) >= min_probability) ||
            !(plane.residualPx(nu, nv, d) < band_px))
          continue;
        if (label == 0) {
          next.push_back(j);
          ++grown;
        }
        label = k;
        claimed_in[static_cast<std::size_t>(j)] = generation;
      }
    }
    frontier.swap(next);
  }
  return grown;
}

std::vector<int> groupCoplanarFacades(std::vector<PlaneFit>& fits, const std::vector<Plane>& planes,
                                      const std::optional<StereoCalibration>& calibration, double depth_scale,
                                      double max_angle_deg, double max_turn_deg, double max_extra_rms_ratio)
{
  if (planes.size() != fits.size())
    throw InputError("groupCoplanarFacades: " + std::to_string(fits.size()) + " fits but " +
                     std::to_string(planes.size()) + " planes");
  const std::size_t n = fits.size();
  std::vector<int> group(n);
  std::iota(group.begin(), group.end(), 0);
  std::vector<Plane> plane = planes;
  for (std::size_t k = 0; k < n; ++k)
    fits[k].solve(plane[k]);  // left as given when the fit is degenerate
  std::vector<bool> alive(n, true);
  // The noise a merge is judged against: the pieces' own residuals, summed over a group's pieces. A group's grown
  // fit holds the structure it absorbed, and judged against it each merge made the next one easier.
  std::vector<double> own_rss(n);
  for (std::size_t k = 0; k < n; ++k)
    own_rss[k] = fits[k].residualSumOfSquares();
  const auto rmsOf = [](const PlaneFit& fit) {
    const double rss = fit.residualSumOfSquares();
    return fit.count() > 3 && std::isfinite(rss) ? std::sqrt(rss / static_cast<double>(fit.count())) : -1.0;
  };
  const auto normalOf = [&](const Plane& p) -> Eigen::Vector3d {
    if (calibration) {
      try {
        return p.metric(*calibration).normal;
      } catch (const InputError&) {
      }
    }
    return p.uvdNormal(depth_scale);
  };
  for (;;) {
    double best_rms = std::numeric_limits<double>::infinity();
    std::size_t best_i = n, best_j = n;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n && alive[i]; ++j) {
        if (!alive[j] || dihedralAngleDeg(normalOf(plane[i]), normalOf(plane[j])) > max_angle_deg)
          continue;
        if (rmsOf(fits[i]) < 0.0 || rmsOf(fits[j]) < 0.0)
          continue;
        PlaneFit both = fits[i];
        both.merge(fits[j]);
        const double rms = rmsOf(both);
        // What one plane costs over two: the RMS the union's fit adds to the pieces' residuals, against their own.
        const double rss_i = own_rss[i], rss_j = own_rss[j];
        const double n_both = static_cast<double>(both.count());
        const double extra = std::sqrt(std::max(0.0, both.residualSumOfSquares() - rss_i - rss_j) / n_both);
        const double pooled = std::sqrt((rss_i + rss_j) / n_both);
        // The union's plane must stay that of the larger piece: two parallel walls side by side, one behind the
        // other, are fitted by one tilted plane with little extra residual.
        Plane union_plane;
        const std::size_t larger = fits[i].count() >= fits[j].count() ? i : j;
        const bool ok = extra <= max_extra_rms_ratio * pooled && both.solve(union_plane) &&
                        dihedralAngleDeg(normalOf(union_plane), normalOf(plane[larger])) <= max_turn_deg;
        if (rms >= 0.0 && ok && rms < best_rms) {
          best_rms = rms;
          best_i = i;
          best_j = j;
        }
      }
    if (best_i == n)
      break;
    fits[best_i].merge(fits[best_j]);
    fits[best_i].solve(plane[best_i]);
    own_rss[best_i] += own_rss[best_j];
    alive[best_j] = false;
    for (int& g : group)
      if (g == static_cast<int>(best_j))
        g = static_cast<int>(best_i);
  }
  // Renumber the groups in the order of their first member.
  std::vector<int> index_of(n, -1), out(n);
  int next = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (index_of[static_cast<std::size_t>(group[k])] < 0)
      index_of[static_cast<std::size_t>(group[k])] = next++;
    out[k] = index_of[static_cast<std::size_t>(group[k])];
  }
  return out;
}

namespace {

/// The fits of each kept facade's band inliers (labels.labels value k + 1 is kept facade facade_of[k + 1], -1 when
/// not kept), by the means of their pixels in each block of block_px × block_px, each weighted by its pixels. Noise
/// that is independent from pixel to pixel averages out of those fits' residuals; noise correlated over a block
/// (SGBM's local biases) stays in them, as does a second plane's structure.
std::vector<PlaneFit> blockMeanFits(const cv::Mat& disparity_px, const FacadeLabels& labels,
                                    const std::vector<int>& facade_of, std::size_t facades, double band_px,
                                    int block_px)
{
  struct Sums
  {
    std::size_t n = 0;
    double su = 0, sv = 0, sd = 0;
  };
  std::vector<PlaneFit> fits(facades);
  std::vector<Sums> sums(facades);
  std::vector<int> touched;
  for (int v0 = 0; v0 < disparity_px.rows; v0 += block_px)
    for (int u0 = 0; u0 < disparity_px.cols; u0 += block_px) {
      touched.clear();
      for (int v = v0; v < std::min(v0 + block_px, disparity_px.rows); ++v)
        for (int u = u0; u < std::min(u0 + block_px, disparity_px.cols); ++u) {
          const std::uint16_t label = labels.labels.at<std::uint16_t>(v, u);
          const int i = facade_of[label];
          const float d = disparity_px.at<float>(v, u);
          if (i < 0 || !isValidDisparity(d) || !(labels.planes[label - 1U].residualPx(u, v, d) < band_px))
            continue;
          Sums& s = sums[static_cast<std::size_t>(i)];
          if (s.n == 0)
            touched.push_back(i);
          ++s.n, s.su += u, s.sv += v, s.sd += d;
        }
      for (const int i : touched) {
        Sums& s = sums[static_cast<std::size_t>(i)];
        const double n = static_cast<double>(s.n);
        fits[static_cast<std::size_t>(i)].addMean(s.su / n, s.sv / n, s.sd / n, s.n);
        s = Sums();
      }
    }
  return fits;
}

/// Each facade of result.facades: its pixels, the band inliers of its plane, their fit's covariance and residual.
void describeFacades(const cv::Mat& disparity_px, double band_px, bool refit_planes, FacadeSegmentation& result)
{
  const int width = disparity_px.cols;
  std::vector<PlaneFit> facade_fits(result.planes.size());
  for (int v = 0; v < disparity_px.rows; ++v)
    for (int u = 0; u < width; ++u) {
      const int id = result.facades.at<std::uint16_t>(v, u);
      if (id == 0)
        continue;
      SegmentedFacade& facade = result.planes[static_cast<std::size_t>(id - 1)];
      facade.indices.indices.push_back(v * width + u);
      const float d = disparity_px.at<float>(v, u);
      if (isValidDisparity(d) && facade.plane.residualPx(u, v, d) < band_px) {
        facade_fits[static_cast<std::size_t>(id - 1)].add(u, v, d);
        ++facade.inliers;
      }
    }
  for (std::size_t i = 0; i < result.planes.size(); ++i) {
    SegmentedFacade& facade = result.planes[i];
    Plane fitted;
    if (facade_fits[i].solve(fitted, facade.covariance, facade.residual_rms_px)) {
      facade.covariance *= bandLimitedCovarianceFactor(facade.residual_rms_px, band_px);
      if (refit_planes)
        facade.plane = fitted;
    }
  }
}

}  // namespace

FacadeSegmentation FacadeSegmenter::segmentWith(const cv::Mat& disparity_px, const cv::Mat& probability,
                                                const std::optional<SceneGeometry>& geometry)
{
  if (probability.type() != CV_32FC1 || probability.size() != disparity_px.size())
    throw InputError("FacadeSegmenter: the probability map must be CV_32FC1 of the disparity map's size " +
                     std::to_string(disparity_px.cols) + "x" + std::to_string(disparity_px.rows));
  const std::optional<StereoCalibration> calibration =
      geometry ? std::optional<StereoCalibration>(geometry->calibration) : std::nullopt;

  const auto start = Clock::now();
  FacadeSegmentation result;
  if (geometry)
    result.ground = geometry->ground;
  FacadeLabeler& labeler = labeler_;
  const detail::Lattice lattice{options_.lattice_step, disparity_px.cols, disparity_px.rows};
  // On the lattice a region has step² fewer sites and a border step times shorter: γ follows the lattice's width
  // (smoothness_reference_width_px), or is divided by the step here when the options hold γ fixed.
  FacadeLabeler::Options labeler_options = options_.labeler;
  if (lattice.step > 1 && labeler_options.smoothness_reference_width_px == 0) {
    labeler_options.gamma_mid /= lattice.step;
    labeler_options.gamma_high /= lattice.step;
  }
  labeler.setOptions(labeler_options);
  // The mid level first: it needs nothing from the planes, and a bad probability map fails before any work.
  BuildingLabels building;
  cv::Mat coarse_mask;  // the mid level's mask on the lattice
  if (lattice.step == 1) {
    building = labeler.labelBuilding(probability);
  } else {
    const auto mid_start = Clock::now();
    checkProbabilityMap(probability);  // on the pixels, not averaged away over a block
    coarse_mask = labeler.labelBuilding(lattice.coarseProbability(probability)).mask;
    // The mask's boundary placed again on the pixels by the same energy, the blocks away from it fixed.
    building = labeler.relabelBuilding(probability, lattice.fine(coarse_mask), lattice.boundary(coarse_mask));
    building.ms = msSince(mid_start);
  }
  result.building = building.mask;
  result.mid_energy = building.energy;

  auto stage = Clock::now();
  result.candidates = candidates_.extract(disparity_px, calibration);
  const double candidates_ms = msSince(stage);
  // The verticality prior: only candidates standing near vertical are offered as facades.
  const bool vertical_prior = geometry && options_.max_facade_tilt_deg < 90.0;
  const auto tooTilted = [&](const Plane& plane) {
    if (!vertical_prior)
      return false;
    try {
      return !(geometry->ground.tiltFromVerticalDeg(plane.metric(geometry->calibration).normal) <=
               options_.max_facade_tilt_deg);
    } catch (const InputError&) {
      return true;  // no metric form: no facade
    }
  };
  std::vector<Plane> candidate_planes;
  std::vector<int> candidate_of;  // candidate_planes[k] is result.candidates.planes[candidate_of[k]]
  for (std::size_t k = 0; k < result.candidates.planes.size(); ++k)
    if (!tooTilted(result.candidates.planes[k].plane)) {
      candidate_planes.push_back(result.candidates.planes[k].plane);
      candidate_of.push_back(static_cast<int>(k));
    }

  FacadeLabels labels;
  if (lattice.step == 1) {
    labels = labeler.labelFacades(disparity_px, result.building, candidate_planes);
  } else {
    const auto high_start = Clock::now();
    const FacadeLabels coarse = labeler.labelFacades(lattice.coarseDisparity(disparity_px), coarse_mask,
                                                     lattice.toCoarse(candidate_planes));
    const double boundary_band_px =
        options_.labeler.plane_residual_scale_px > 0.0 ? options_.labeler.plane_residual_scale_px : 1.5;
    labels = lattice.fineLabels(coarse, disparity_px, result.building, boundary_band_px,
                                options_.labeler.refit_inlier_px, options_.labeler.enclosed_holes_only);
    labels.ms = msSince(high_start);
  }
  result.high_energy = labels.energy;

  // Facades: the labels in use, numbered 1..n in candidate order, each with the fit of its band inliers.
  stage = Clock::now();
  const int width = disparity_px.cols;
  const double band_px = options_.labeler.refit_inlier_px;
  std::vector<int> kept;  // label k - 1 of each kept facade
  for (std::size_t k = 0; k < labels.pixels.size(); ++k)
    if (labels.pixels[k] > 0 && static_cast<std::size_t>(labels.pixels[k]) >= options_.min_facade_px &&
        !tooTilted(labels.planes[k]))
      kept.push_back(static_cast<int>(k));
  std::vector<int> facade_of(candidate_planes.size() + 1, -1);  // label → index into kept
  for (std::size_t i = 0; i < kept.size(); ++i)
    facade_of[static_cast<std::size_t>(kept[i]) + 1] = static_cast<int>(i);
  std::vector<PlaneFit> fits;  // the labeler's, of each label's pixels in the band of its plane
  std::vector<Plane> kept_planes;
  for (const int k : kept) {
    fits.push_back(labels.fits[static_cast<std::size_t>(k)]);
    kept_planes.push_back(labels.planes[static_cast<std::size_t>(k)]);
  }
  // One facade, one label: merging moves each kept facade into a group, whose plane is the fit of its union.
  std::vector<int> group_of(kept.size());
  std::iota(group_of.begin(), group_of.end(), 0);
  if (options_.merge_coplanar && kept.size() > 1 && options_.merge_block_px > 1)
    fits = blockMeanFits(disparity_px, labels, facade_of, kept.size(), band_px, options_.merge_block_px);
  if (options_.merge_coplanar && kept.size() > 1)
    group_of =
        groupCoplanarFacades(fits, kept_planes, calibration, options_.candidates.depth_scale,
                             options_.merge_max_angle_deg, options_.merge_max_turn_deg, options_.merge_max_extra_rms);
  const int groups = kept.empty() ? 0 : *std::max_element(group_of.begin(), group_of.end()) + 1;
  for (int g = 0; g < groups; ++g) {
    SegmentedFacade facade;
    facade.id = g + 1;
    const auto first = static_cast<std::size_t>(std::find(group_of.begin(), group_of.end(), g) - group_of.begin());
    facade.candidate_id = result.candidates.planes[static_cast<std::size_t>(candidate_of[kept[first]])].id;
    facade.plane = kept_planes[first];
    if (std::count(group_of.begin(), group_of.end(), g) > 1)
      fits[first].solve(facade.plane);  // the merged facades' plane: the fit of their union
    result.planes.push_back(std::move(facade));
  }
  // A merged facade's plane is refitted to the union's pixels within the band of that plane (twice): the pieces'
  // own bands held pixels the union's plane does not explain.
  std::vector<bool> merged(static_cast<std::size_t>(groups), false);
  for (int g = 0; g < groups; ++g)
    merged[static_cast<std::size_t>(g)] = std::count(group_of.begin(), group_of.end(), g) > 1;
  for (int round = 0; round < 2 && std::find(merged.begin(), merged.end(), true) != merged.end(); ++round) {
    std::vector<PlaneFit> union_fits(static_cast<std::size_t>(groups));
    for (int v = 0; v < disparity_px.rows; ++v)
      for (int u = 0; u < width; ++u) {
        const int i = facade_of[labels.labels.at<std::uint16_t>(v, u)];
        if (i < 0)
          continue;
        const auto g = static_cast<std::size_t>(group_of[static_cast<std::size_t>(i)]);
        const float d = disparity_px.at<float>(v, u);
        if (merged[g] && isValidDisparity(d) && result.planes[g].plane.residualPx(u, v, d) < band_px)
          union_fits[g].add(u, v, d);
      }
    for (std::size_t g = 0; g < union_fits.size(); ++g)
      if (merged[g])
        union_fits[g].solve(result.planes[g].plane);
  }
  result.facades = cv::Mat(disparity_px.size(), CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < disparity_px.rows; ++v)
    for (int u = 0; u < width; ++u) {
      const int i = facade_of[labels.labels.at<std::uint16_t>(v, u)];
      if (i >= 0)
        result.facades.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(group_of[static_cast<std::size_t>(i)] + 1);
    }
  if (options_.split_creases && !result.planes.empty()) {
    std::vector<Plane> facade_planes;
    for (const SegmentedFacade& facade : result.planes)
      facade_planes.push_back(facade.plane);
    const std::vector<int> parent = splitFacadesAtCreases(
        disparity_px, facade_planes, result.facades, options_.split_band_px, band_px, options_.merge_block_px,
        options_.split_min_ratio, options_.split_min_f, options_.split_min_share, options_.split_max_pieces,
        [&](const Plane& plane) { return !tooTilted(plane); });
    // The pieces, numbered as they come: a split facade's first piece keeps its number.
    std::vector<SegmentedFacade> pieces;
    for (std::size_t k = 0; k < facade_planes.size(); ++k) {
      SegmentedFacade facade;
      facade.id = static_cast<int>(k + 1);
      facade.candidate_id = result.planes[static_cast<std::size_t>(parent[k])].candidate_id;
      facade.plane = facade_planes[k];
      pieces.push_back(std::move(facade));
    }
    result.planes = std::move(pieces);
  }
  if (options_.grow_facades && !result.planes.empty()) {
    std::vector<Plane> facade_planes;
    for (const SegmentedFacade& facade : result.planes)
      facade_planes.push_back(facade.plane);
    growFacades(disparity_px, probability, facade_planes, options_.grow_band_px, options_.grow_min_probability,
                result.facades);
    result.building = result.building.clone();  // the labeler's mask stays as it was
    result.building.setTo(255, result.facades != 0);
  }
  // On a coarser lattice the labels' planes were fitted to block means: each facade's plane is then the fit of its
  // pixels in the band, the fit whose covariance and residual it reports.
  describeFacades(disparity_px, band_px, lattice.step > 1, result);
  result.probability = probability;
  result.timing_ms = {{"candidates", candidates_ms},
                      {"mid_level", building.ms},
                      {"high_level", labels.ms},
                      {"facades", msSince(stage)},
                      {"total", msSince(start)}};
  return result;
}

}  // namespace facade
