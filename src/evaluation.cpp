#include "facade/evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include <Eigen/LU>

#include "facade/errors.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"

namespace facade {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(double num, double den)
{
  return den > 0.0 ? num / den : kNaN;
}

void requireMask(const cv::Mat& m, const cv::Size& size, const char* what, int type = CV_8UC1)
{
  if (m.type() != type || m.size() != size)
    throw InputError(std::string("evaluation: ") + what + " must be " + (type == CV_8UC1 ? "CV_8UC1" : "CV_16UC1") +
                     " of size " + std::to_string(size.width) + "x" + std::to_string(size.height));
}

bool inside(const cv::Mat& where, int v, int u)
{
  return where.empty() || where.at<std::uint8_t>(v, u) != 0;
}

}  // namespace

void ConfusionMatrix::add(const cv::Mat& predicted, const cv::Mat& truth, const cv::Mat& where)
{
  requireMask(predicted, truth.size(), "the predicted mask");
  requireMask(truth, predicted.size(), "the true mask");
  if (!where.empty())
    requireMask(where, truth.size(), "the pixel selection");
  for (int v = 0; v < truth.rows; ++v)
    for (int u = 0; u < truth.cols; ++u) {
      if (!inside(where, v, u))
        continue;
      const bool said = predicted.at<std::uint8_t>(v, u) != 0;
      const bool is = truth.at<std::uint8_t>(v, u) != 0;
      ++(is ? (said ? tp : fn) : (said ? fp : tn));
    }
}

ConfusionMatrix& ConfusionMatrix::operator+=(const ConfusionMatrix& other)
{
  tp += other.tp;
  fn += other.fn;
  fp += other.fp;
  tn += other.tn;
  return *this;
}

double ConfusionMatrix::buildingRatePercent() const
{
  return 100.0 * ratio(tp, tp + fn);
}
double ConfusionMatrix::backgroundRatePercent() const
{
  return 100.0 * ratio(tn, tn + fp);
}
double ConfusionMatrix::precision() const
{
  return ratio(tp, tp + fp);
}
double ConfusionMatrix::recall() const
{
  return ratio(tp, tp + fn);
}
double ConfusionMatrix::fScore() const
{
  return ratio(2.0 * tp, 2.0 * tp + fp + fn);
}
double ConfusionMatrix::accuracy() const
{
  return ratio(tp + tn, total());
}

RocCurve::RocCurve(int bins)
{
  if (bins < 1 || bins > 1000000)
    throw InputError("RocCurve: bins must be 1-1000000");
  building_.assign(bins, 0.0);
  background_.assign(bins, 0.0);
}

void RocCurve::add(const cv::Mat& probability, const cv::Mat& truth, const cv::Mat& where)
{
  requireMask(truth, probability.size(), "the true mask");
  if (probability.type() != CV_32FC1)
    throw InputError("RocCurve::add: the probabilities must be CV_32FC1");
  if (!where.empty())
    requireMask(where, truth.size(), "the pixel selection");
  const int bins = static_cast<int>(building_.size());
  for (int v = 0; v < truth.rows; ++v)
    for (int u = 0; u < truth.cols; ++u) {
      if (!inside(where, v, u))
        continue;
      const float p = probability.at<float>(v, u);
      if (!(p >= 0.0f && p <= 1.0f))
        throw InputError("RocCurve::add: a probability outside [0, 1] at (" + std::to_string(u) + ", " +
                         std::to_string(v) + ")");
      const int bin = std::min(bins - 1, static_cast<int>(p * bins));
      (truth.at<std::uint8_t>(v, u) ? building_ : background_)[bin] += 1.0;
    }
}

RocCurve& RocCurve::operator+=(const RocCurve& other)
{
  if (other.building_.size() != building_.size())
    throw InputError("RocCurve: cannot add a curve of " + std::to_string(other.building_.size()) + " bins to one of " +
                     std::to_string(building_.size()));
  for (std::size_t b = 0; b < building_.size(); ++b) {
    building_[b] += other.building_[b];
    background_[b] += other.background_[b];
  }
  return *this;
}

std::vector<RocCurve::Point> RocCurve::points() const
{
  const int bins = static_cast<int>(building_.size());
  double positives = 0.0, negatives = 0.0;
  for (int b = 0; b < bins; ++b) {
    positives += building_[b];
    negatives += background_[b];
  }
  std::vector<Point> curve;
  curve.push_back({1.0, 0.0, 0.0});
  double tp = 0.0, fp = 0.0;
  for (int b = bins - 1; b >= 0; --b) {
    tp += building_[b];
    fp += background_[b];
    curve.push_back({static_cast<double>(b) / bins, ratio(fp, negatives), ratio(tp, positives)});
  }
  return curve;
}

double RocCurve::auc() const
{
  double positives = 0.0, negatives = 0.0, area = 0.0, below = 0.0;
  for (std::size_t b = 0; b < building_.size(); ++b) {
    area += building_[b] * (below + 0.5 * background_[b]);
    below += background_[b];
    positives += building_[b];
    negatives += background_[b];
  }
  return ratio(area, positives * negatives);
}

double FacadeEvaluation::meanAngleDeg(bool uvd) const
{
  return ratio(uvd ? uvd_angle_sum_deg : angle_sum_deg, static_cast<double>(angle_pixels));
}

double FacadeEvaluation::detectionRate() const
{
  const auto detected =
      std::count_if(facades.begin(), facades.end(), [](const FacadeComparison& f) { return f.detected; });
  return ratio(static_cast<double>(detected), static_cast<double>(facades.size()));
}

double FacadeEvaluation::segmentsPerDetectedFacade() const
{
  double detected = 0.0, segments = 0.0;
  for (const FacadeComparison& f : facades)
    if (f.detected) {
      detected += 1.0;
      segments += f.segments;
    }
  return ratio(segments, detected);
}

FacadeEvaluation::Table4Row FacadeEvaluation::table4(bool best, bool uvd) const
{
  Table4Row row;
  double weighted = 0.0, weight = 0.0, share = 0.0;
  for (const FacadeComparison& f : facades) {
    const FacadeComparison::Choice& c = best ? f.best : f.largest;
    if (c.label == 0)
      continue;
    const double angle = metric && c.angle_metric_deg && !uvd ? *c.angle_metric_deg : c.angle_uvd_deg;
    weighted += angle * static_cast<double>(c.pixels);
    weight += static_cast<double>(c.pixels);
    share += c.share;
    ++row.facades;
  }
  row.mean_angle_deg = ratio(weighted, weight);
  row.mean_share_percent = 100.0 * ratio(share, row.facades);
  return row;
}

FacadeEvaluation& FacadeEvaluation::operator+=(const FacadeEvaluation& other)
{
  if (!facades.empty() || angle_pixels > 0) {
    if (metric != other.metric && (!other.facades.empty() || other.angle_pixels > 0))
      throw InputError("FacadeEvaluation: cannot add metric and (u, v, -D) angles together");
  } else {
    metric = other.metric;
  }
  facades.insert(facades.end(), other.facades.begin(), other.facades.end());
  for (std::size_t b = 0; b < angle_histogram.size(); ++b) {
    angle_histogram[b] += other.angle_histogram[b];
    uvd_angle_histogram[b] += other.uvd_angle_histogram[b];
  }
  angle_sum_deg += other.angle_sum_deg;
  uvd_angle_sum_deg += other.uvd_angle_sum_deg;
  angle_pixels += other.angle_pixels;
  return *this;
}

FacadeEvaluation evaluateFacades(const cv::Mat& labels, const std::vector<Plane>& planes, const cv::Mat& truth_ids,
                                 const std::map<int, Plane>& truth_planes,
                                 const std::optional<StereoCalibration>& calibration,
                                 const FacadeEvaluationOptions& options)
{
  requireMask(labels, truth_ids.size(), "the plane labels", CV_16UC1);
  requireMask(truth_ids, labels.size(), "the truth facade ids", CV_16UC1);
  if (!(options.min_coverage >= 0.0 && options.min_coverage <= 1.0) ||
      !(options.min_segment_share >= 0.0 && options.min_segment_share <= 1.0) || !(options.depth_scale > 0.0))
    throw InputError("evaluateFacades: min_coverage and min_segment_share must be in [0, 1], depth_scale > 0");

  // Pixels per (truth facade, label).
  std::map<int, std::map<int, long long>> overlap;
  std::map<int, long long> facade_pixels;
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const int id = truth_ids.at<std::uint16_t>(v, u);
      if (id == 0)
        continue;
      const int label = labels.at<std::uint16_t>(v, u);
      if (label > static_cast<int>(planes.size()))
        throw InputError("evaluateFacades: label " + std::to_string(label) + " has no plane (" +
                         std::to_string(planes.size()) + " given)");
      ++facade_pixels[id];
      ++overlap[id][label];
    }

  FacadeEvaluation result;
  result.metric = calibration.has_value();
  const double frame = static_cast<double>(labels.total());
  for (const auto& [id, pixels] : facade_pixels) {
    const auto truth = truth_planes.find(id);
    if (truth == truth_planes.end())
      throw InputError("evaluateFacades: truth facade " + std::to_string(id) + " has no plane");
    const Eigen::Vector3d truth_uvd = truth->second.uvdNormal(options.depth_scale);
    std::optional<Eigen::Vector3d> truth_metric;
    if (calibration)
      truth_metric = truth->second.metric(*calibration).normal;

    FacadeComparison f;
    f.id = id;
    f.pixels = pixels;
    f.frame_share = static_cast<double>(pixels) / frame;
    long long labelled = 0;
    for (const auto& [label, count] : overlap[id]) {
      if (label == 0)
        continue;
      labelled += count;
      const double share = static_cast<double>(count) / static_cast<double>(pixels);
      FacadeComparison::Choice c;
      c.label = label;
      c.pixels = count;
      c.share = share;
      c.frame_share = static_cast<double>(count) / frame;
      const Plane& plane = planes[static_cast<std::size_t>(label - 1)];
      c.angle_uvd_deg = dihedralAngleDeg(plane.uvdNormal(options.depth_scale), truth_uvd);
      if (truth_metric)
        c.angle_metric_deg = dihedralAngleDeg(plane.metric(*calibration).normal, *truth_metric);
      const double angle = c.angle_metric_deg ? *c.angle_metric_deg : c.angle_uvd_deg;
      // Fig. 8 counts every labelled pixel of the facade.
      result.angle_histogram[std::min<std::size_t>(8, static_cast<std::size_t>(angle / 10.0))] += count;
      result.angle_sum_deg += angle * static_cast<double>(count);
      result.angle_pixels += count;
      result.uvd_angle_histogram[std::min<std::size_t>(8, static_cast<std::size_t>(c.angle_uvd_deg / 10.0))] += count;
      result.uvd_angle_sum_deg += c.angle_uvd_deg * static_cast<double>(count);
      if (share < options.min_segment_share)
        continue;
      ++f.segments;
      if (f.largest.label == 0 || count > f.largest.pixels)
        f.largest = c;
      const double best_angle = f.best.angle_metric_deg ? *f.best.angle_metric_deg : f.best.angle_uvd_deg;
      if (f.best.label == 0 || angle < best_angle)
        f.best = c;
    }
    f.covered = static_cast<double>(labelled) / static_cast<double>(pixels);
    f.detected = f.covered >= options.min_coverage && labelled > 0;
    result.facades.push_back(f);
  }
  return result;
}

std::map<int, Plane> fitTruthPlanes(const cv::Mat& disparity_px, const cv::Mat& truth_ids, double inlier_px,
                                    unsigned seed)
{
  if (disparity_px.type() != CV_32FC1)
    throw InputError("fitTruthPlanes: the disparity must be CV_32FC1");
  requireMask(truth_ids, disparity_px.size(), "the truth facade ids", CV_16UC1);
  if (!(inlier_px > 0.0))
    throw InputError("fitTruthPlanes: inlier_px must be positive");
  struct Sample
  {
    float u, v, d;
  };
  std::map<int, std::vector<Sample>> points;
  for (int v = 0; v < disparity_px.rows; ++v)
    for (int u = 0; u < disparity_px.cols; ++u) {
      const int id = truth_ids.at<std::uint16_t>(v, u);
      const float d = disparity_px.at<float>(v, u);
      if (id != 0 && std::isfinite(d) && d > 0.0f)
        points[id].push_back({static_cast<float>(u), static_cast<float>(v), d});
    }
  // RANSAC over 3-point disparity planes D = a u + b v + c, a fixed budget, then least squares on the inliers.
  constexpr int kIterations = 500;
  std::mt19937 rng(seed);
  std::map<int, Plane> planes;
  for (const auto& [id, samples] : points) {
    if (samples.size() < 3)
      continue;
    std::uniform_int_distribution<std::size_t> pick(0, samples.size() - 1);
    Plane best;
    std::size_t best_count = 0;
    for (int it = 0; it < kIterations; ++it) {
      const Sample& p = samples[pick(rng)];
      const Sample& q = samples[pick(rng)];
      const Sample& r = samples[pick(rng)];
      Eigen::Matrix3d a;
      a << p.u, p.v, 1.0, q.u, q.v, 1.0, r.u, r.v, 1.0;
      if (std::abs(a.determinant()) < 1e-9)
        continue;
      const Eigen::Vector3d abc = a.inverse() * Eigen::Vector3d(p.d, q.d, r.d);
      const Plane candidate(abc[0], abc[1], abc[2]);
      std::size_t count = 0;
      for (const Sample& s : samples)
        count += candidate.residualPx(s.u, s.v, s.d) < inlier_px;
      if (count > best_count) {
        best_count = count;
        best = candidate;
      }
    }
    if (best_count < 3)
      continue;
    PlaneFit fit;
    for (const Sample& s : samples)
      if (best.residualPx(s.u, s.v, s.d) < inlier_px)
        fit.add(s.u, s.v, s.d);
    Plane refined;
    planes[id] = fit.solve(refined) ? refined : best;
  }
  return planes;
}

std::string cityscapesName(int id)
{
  // Cityscapes' label ids (cityscapesScripts, labels.py).
  static const char* const kNames[] = {"unlabeled",  "ego vehicle",   "rectification border",
                                       "out of roi", "static",        "dynamic",
                                       "ground",     "road",          "sidewalk",
                                       "parking",    "rail track",    "building",
                                       "wall",       "fence",         "guard rail",
                                       "bridge",     "tunnel",        "pole",
                                       "polegroup",  "traffic light", "traffic sign",
                                       "vegetation", "terrain",       "sky",
                                       "person",     "rider",         "car",
                                       "truck",      "bus",           "caravan",
                                       "trailer",    "train",         "motorcycle",
                                       "bicycle"};
  constexpr int kCount = static_cast<int>(sizeof(kNames) / sizeof(kNames[0]));
  return id >= 0 && id < kCount ? kNames[id] : "class " + std::to_string(id);
}

const std::vector<ClassGroup>& streetClutterGroups()
{
  static const std::vector<ClassGroup> groups{{"sky", {23}},
                                              {"vegetation", {21}},
                                              {"vehicle", {26, 27, 28, 29, 30, 31, 32, 33}},
                                              {"pole / sign", {17, 18, 19, 20}}};
  return groups;
}

void ClassBreakdown::add(const cv::Mat& classes, const cv::Mat& building, const cv::Mat& facades,
                         const cv::Mat& disparity_px, const cv::Mat& truth_px)
{
  if (classes.empty() || classes.type() != CV_8UC1)
    throw InputError("ClassBreakdown: the class map must be a non-empty CV_8UC1 map");
  if (!building.empty() && (building.type() != CV_8UC1 || building.size() != classes.size()))
    throw InputError("ClassBreakdown: the building mask must be CV_8UC1 of the class map's size");
  if (!facades.empty() && (facades.type() != CV_16UC1 || facades.size() != classes.size()))
    throw InputError("ClassBreakdown: the facade labels must be CV_16UC1 of the class map's size");
  if (!disparity_px.empty() && (disparity_px.type() != CV_32FC1 || disparity_px.size() != classes.size()))
    throw InputError("ClassBreakdown: the disparity map must be CV_32FC1 of the class map's size");
  if (!truth_px.empty() && (truth_px.type() != CV_32FC1 || truth_px.size() != classes.size()))
    throw InputError("ClassBreakdown: the truth disparity must be CV_32FC1 of the class map's size");
  for (int v = 0; v < classes.rows; ++v) {
    const std::uint8_t* c = classes.ptr<std::uint8_t>(v);
    const std::uint8_t* b = building.empty() ? nullptr : building.ptr<std::uint8_t>(v);
    const std::uint16_t* f = facades.empty() ? nullptr : facades.ptr<std::uint16_t>(v);
    const float* d = disparity_px.empty() ? nullptr : disparity_px.ptr<float>(v);
    const float* t = truth_px.empty() ? nullptr : truth_px.ptr<float>(v);
    for (int u = 0; u < classes.cols; ++u) {
      ++pixels[c[u]];
      called_building[c[u]] += b && b[u] != 0;
      const bool labelled = f && f[u] != 0;
      facade_labelled[c[u]] += labelled;
      facade_labelled_without_disparity[c[u]] += labelled && d && !isValidDisparity(d[u]);
      if (labelled && d && t && isValidDisparity(t[u])) {
        ++facade_labelled_with_truth[c[u]];
        for (std::size_t k = 0; k < kTruthErrorPx.size(); ++k)
          facade_labelled_off_truth[k][c[u]] +=
              !isValidDisparity(d[u]) || !(std::abs(d[u] - t[u]) <= kTruthErrorPx[k]);
      }
    }
  }
}

ClassBreakdown& ClassBreakdown::operator+=(const ClassBreakdown& other)
{
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    pixels[k] += other.pixels[k];
    called_building[k] += other.called_building[k];
    facade_labelled[k] += other.facade_labelled[k];
    facade_labelled_without_disparity[k] += other.facade_labelled_without_disparity[k];
    facade_labelled_with_truth[k] += other.facade_labelled_with_truth[k];
    for (std::size_t t = 0; t < kTruthErrorPx.size(); ++t)
      facade_labelled_off_truth[t][k] += other.facade_labelled_off_truth[t][k];
  }
  return *this;
}

namespace {

long long sumOf(const std::array<long long, 256>& counts, const std::vector<int>& ids)
{
  long long sum = 0;
  for (const int id : ids)
    if (id >= 0 && id < 256)
      sum += counts[static_cast<std::size_t>(id)];
  return sum;
}

}  // namespace

long long ClassBreakdown::pixelsOf(const std::vector<int>& ids) const
{
  return sumOf(pixels, ids);
}
long long ClassBreakdown::calledBuildingOf(const std::vector<int>& ids) const
{
  return sumOf(called_building, ids);
}
long long ClassBreakdown::facadeLabelledOf(const std::vector<int>& ids) const
{
  return sumOf(facade_labelled, ids);
}
long long ClassBreakdown::facadeLabelledWithoutDisparityOf(const std::vector<int>& ids) const
{
  return sumOf(facade_labelled_without_disparity, ids);
}
long long ClassBreakdown::facadeLabelledWithTruthOf(const std::vector<int>& ids) const
{
  return sumOf(facade_labelled_with_truth, ids);
}
long long ClassBreakdown::facadeLabelledOffTruthOf(const std::vector<int>& ids, std::size_t threshold) const
{
  return sumOf(facade_labelled_off_truth.at(threshold), ids);
}

void TruthDisparityResiduals::add(const cv::Mat& truth_px, const cv::Mat& region, const cv::Mat& labels,
                                  const std::vector<Plane>& planes, const cv::Mat& disparity_px,
                                  const cv::Mat& building_mask)
{
  if (truth_px.empty() || truth_px.type() != CV_32FC1)
    throw InputError("TruthDisparityResiduals: the truth disparity must be a non-empty CV_32FC1 map");
  if (region.type() != CV_8UC1 || region.size() != truth_px.size() || labels.type() != CV_16UC1 ||
      labels.size() != truth_px.size())
    throw InputError(
        "TruthDisparityResiduals: the region (CV_8UC1) and the labels (CV_16UC1) must have the truth "
        "disparity's size");
  const bool causes = !disparity_px.empty() || !building_mask.empty();
  if (causes && (disparity_px.type() != CV_32FC1 || disparity_px.size() != truth_px.size() ||
                 building_mask.type() != CV_8UC1 || building_mask.size() != truth_px.size()))
    throw InputError(
        "TruthDisparityResiduals: the input disparity (CV_32FC1) and the building mask (CV_8UC1) must "
        "both be given, of the truth disparity's size");
  for (int v = 0; v < truth_px.rows; ++v) {
    const float* truth = truth_px.ptr<float>(v);
    const std::uint8_t* in_region = region.ptr<std::uint8_t>(v);
    const std::uint16_t* label = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < truth_px.cols; ++u) {
      if (!in_region[u] || !std::isfinite(truth[u]))
        continue;
      ++pixels;
      if (label[u] == 0) {
        if (!causes)
          continue;
        const float d = disparity_px.at<float>(v, u);
        if (!isValidDisparity(d))
          ++unlabelled_without_disparity;
        else if (building_mask.at<std::uint8_t>(v, u) == 0)
          ++unlabelled_outside_mask;
        else
          ++unlabelled_in_mask;
        continue;
      }
      if (label[u] > planes.size())
        throw InputError("TruthDisparityResiduals: label " + std::to_string(label[u]) + " has no plane (" +
                         std::to_string(planes.size()) + " given)");
      ++labelled;
      const double residual = std::abs(planes[label[u] - 1].disparityAt(u, v) - truth[u]);
      const auto bin = std::isfinite(residual) ? std::min<double>(kBins - 1, std::floor(residual / kBinPx)) : kBins - 1;
      ++histogram[static_cast<std::size_t>(bin)];
    }
  }
}

TruthDisparityResiduals& TruthDisparityResiduals::operator+=(const TruthDisparityResiduals& other)
{
  pixels += other.pixels;
  labelled += other.labelled;
  unlabelled_without_disparity += other.unlabelled_without_disparity;
  unlabelled_outside_mask += other.unlabelled_outside_mask;
  unlabelled_in_mask += other.unlabelled_in_mask;
  for (std::size_t b = 0; b < histogram.size(); ++b)
    histogram[b] += other.histogram[b];
  return *this;
}

double TruthDisparityResiduals::labelledShare() const
{
  return ratio(static_cast<double>(labelled), static_cast<double>(pixels));
}

double TruthDisparityResiduals::quantilePx(double q) const
{
  if (labelled == 0)
    return std::numeric_limits<double>::quiet_NaN();
  const double wanted = std::clamp(q, 0.0, 1.0) * static_cast<double>(labelled);
  long long seen = 0;
  for (std::size_t b = 0; b < histogram.size(); ++b) {
    seen += histogram[b];
    if (static_cast<double>(seen) >= wanted && seen > 0)
      return (static_cast<double>(b) + 1.0) * kBinPx;
  }
  return kBins * kBinPx;
}

}  // namespace facade
