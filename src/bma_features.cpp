#include "facade/bma_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <Eigen/Core>

#include "facade/errors.h"

namespace facade {

namespace {

constexpr double kPi = 3.14159265358979323846;

enum class Kind
{
  PointX,
  PointY,
  Patch,        // a Haar feature of a patch of the gray image or the disparity statistic
  PixelMap,     // a per-pixel disparity map (gradient, Laplacian, the disparity itself)
  GeometryMap,  // a per-pixel geometry map (height, windowed planarity and tilt)
  Aggregate     // a column of a per-aggregate table
};

enum Hierarchy
{
  kIntensity = 0,
  kDisparity = 1
};

// The Haar shapes, on a patch or on an aggregate's bounding box.
enum Haar
{
  kMean,
  kEdgeH,    // upper half minus lower half
  kEdgeV,    // left half minus right half
  kLineH,    // the middle third of the rows minus the whole
  kLineV,    // the middle third of the columns minus the whole
  kChecker,  // (upper left + lower right - upper right - lower left) / 2
  kCentre,   // the middle third in both directions minus the whole
  kHaarCount
};
const char* const kHaarNames[kHaarCount] = {"mean", "edge_h", "edge_v", "line_h", "line_v", "checker", "centre"};

enum PixelMapIndex
{
  kPixelDisparity,
  kPixelGradX,
  kPixelGradY,
  kPixelGradMagnitude,
  kPixelGradAngle,
  kPixelLaplacian,
  kPixelMapCount
};
const char* const kPixelMapNames[kPixelMapCount] = {"value",          "grad_x",     "grad_y",
                                                    "grad_magnitude", "grad_angle", "laplacian"};

// The groups of per-aggregate columns; a group's table is computed for a level the first time one of its columns
// is asked for.
enum Group
{
  kBase,       // statistic moments, position, shape, PCA, mass, neighbours
  kContext,    // min / max / mean |s_u - s_v| over the neighbours
  kHistogram,  // of the statistic
  kRelHaar,    // Haar shapes on the bounding box
  kGabor,      // intensity only: mean |response| per orientation, histogram of the strongest orientation
  kColor,      // intensity only: Lab a and b means and histograms
  kGradient,   // disparity only: Eq. 8 gradients and the Laplacian
  kGeometry,   // intensity only: valid share, plane fit residual and tilt, heights of the valid pixels
  kGroupCount
};

enum GeometryColumn
{
  kValidShare,
  kPlaneRms,
  kPlaneTilt,
  kHeightMean,
  kHeightMin,
  kHeightMax,
  kGeometryCount
};
const char* const kGeometryNames[kGeometryCount] = {"valid_share", "plane_rms",  "tilt",
                                                    "height.mean", "height.min", "height.max"};
// Values of a geometric feature where it is undefined (no valid disparity, too few pixels for a plane): outside
// every real value, so a stump's threshold sets them apart.
constexpr float kNoHeightM = -100.0f;
constexpr float kNoPlane = -1.0f;
// A plane fit needs this many valid pixels.
constexpr int kMinPlanePixels = 6;

enum BaseColumn
{
  kBaseMean,
  kBaseM2,
  kBaseM3,
  kBaseX,
  kBaseY,
  kBaseMx2,
  kBaseMy2,
  kBaseElongation,
  kBaseRectangularity,
  kBasePcaL1,
  kBasePcaL2,
  kBasePcaRatio,
  kBasePcaCov,
  kBaseMass,
  kBaseNeighbours,
  kBaseCount
};
const char* const kBaseNames[kBaseCount] = {
    "mean",           "m2",     "m3",     "x",         "y",       "x.m2", "y.m2",      "elongation",
    "rectangularity", "pca.l1", "pca.l2", "pca.ratio", "pca.cov", "mass", "neighbours"};

enum GradientColumn
{
  kGradXMean,
  kGradYMean,
  kGradXRange,
  kGradYRange,
  kGradMagnitude,
  kGradAngle,
  kLaplacianMean,
  kLaplacianAbsMean,
  kGradientCount
};
const char* const kGradientNames[kGradientCount] = {"grad_x.mean",    "grad_y.mean",       "grad_x.range",
                                                    "grad_y.range",   "grad.magnitude",    "grad.angle",
                                                    "laplacian.mean", "laplacian.abs_mean"};

struct Recipe
{
  Kind kind = Kind::PointX;
  int hierarchy = kIntensity;  // Patch: the image patched; Aggregate: the hierarchy
  int level = -1;
  int group = kBase;
  int column = 0;  // Patch: Haar shape; PixelMap: map index; Aggregate: column in the group's table
  int side = 0;    // Patch side in pixels
};

using Table = std::vector<std::vector<float>>;  // columns × aggregates

/// Each aggregate's bounding box, [x0, x1] × [y0, y1] in pixels (inclusive), indexed by aggregate.
struct Boxes
{
  std::vector<int> x0, x1, y0, y1;
};

}  // namespace

namespace detail {

struct BmaRecipes
{
  std::vector<Recipe> list;
};

struct BmaFrameData
{
  BmaFeatures::Options options;
  std::shared_ptr<const BmaRecipes> recipes;
  int width = 0;
  int height = 0;
  cv::Mat gray;       // CV_8UC1
  cv::Mat lab;        // CV_8UC3 when colour features are on
  cv::Mat statistic;  // CV_32FC1 disparity with invalid at 0
  cv::Mat valid;      // CV_8UC1
  std::optional<SceneGeometry> geometry;
  AggregateHierarchy hierarchies[2];

  // Filled on demand.
  cv::Mat integral[2];                                // CV_64F sums of gray and of the disparity statistic
  std::vector<cv::Mat> pixel_maps;                    // kPixelMapCount CV_32F maps
  cv::Mat height_m;                                   // CV_32F metres above the ground, kNoHeightM where invalid
  std::vector<cv::Mat> geometry_maps;                 // height, then per window plane_rms and tilt, CV_32F
  std::vector<cv::Mat> gabor;                         // |response| per orientation, CV_32F
  cv::Mat gabor_strongest;                            // CV_8U orientation index of the largest |response|
  std::map<std::tuple<int, int, int>, Table> tables;  // (hierarchy, level, group)
  std::map<std::pair<int, int>, Boxes> boxes;         // (hierarchy, level): shape and relative Haar features
};

}  // namespace detail

namespace {

/// Mean of the statistic over [x0, x1) × [y0, y1) clipped to the frame; \p fallback when nothing is left.
double rectMean(const cv::Mat& integral, int x0, int y0, int x1, int y1, double fallback)
{
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, integral.cols - 1);
  y1 = std::min(y1, integral.rows - 1);
  if (x1 <= x0 || y1 <= y0)
    return fallback;
  const double sum = integral.at<double>(y1, x1) - integral.at<double>(y0, x1) - integral.at<double>(y1, x0) +
                     integral.at<double>(y0, x0);
  return sum / (static_cast<double>(x1 - x0) * (y1 - y0));
}

/// A Haar shape on the box [x0, x1) × [y0, y1) (which may stick out of the frame).
double haarValue(const cv::Mat& integral, int shape, int x0, int y0, int x1, int y1)
{
  const double whole = rectMean(integral, x0, y0, x1, y1, 0.0);
  const int xm = (x0 + x1) / 2, ym = (y0 + y1) / 2;
  const int x13 = x0 + (x1 - x0) / 3, x23 = x1 - (x1 - x0) / 3;
  const int y13 = y0 + (y1 - y0) / 3, y23 = y1 - (y1 - y0) / 3;
  switch (shape) {
    case kMean:
      return whole;
    case kEdgeH:
      return rectMean(integral, x0, y0, x1, ym, whole) - rectMean(integral, x0, ym, x1, y1, whole);
    case kEdgeV:
      return rectMean(integral, x0, y0, xm, y1, whole) - rectMean(integral, xm, y0, x1, y1, whole);
    case kLineH:
      return rectMean(integral, x0, y13, x1, y23, whole) - whole;
    case kLineV:
      return rectMean(integral, x13, y0, x23, y1, whole) - whole;
    case kChecker:
      return 0.5 * (rectMean(integral, x0, y0, xm, ym, whole) + rectMean(integral, xm, ym, x1, y1, whole) -
                    rectMean(integral, xm, y0, x1, ym, whole) - rectMean(integral, x0, ym, xm, y1, whole));
    case kCentre:
      return rectMean(integral, x13, y13, x23, y23, whole) - whole;
    default:
      return 0.0;
  }
}

/// Eq. 8 sampled on [-3σ, 3σ], as a correlation kernel scaled so that a ramp of slope a gives exactly a.
cv::Mat gaussianDerivativeKernel(double sigma)
{
  const int half = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  cv::Mat kernel(1, 2 * half + 1, CV_32F);
  double moment = 0.0;
  std::vector<double> taps(2 * half + 1);
  for (int i = -half; i <= half; ++i) {
    // -dG/dx at -i: correlation at offset i weighs f(u + i) by this, so a rising ramp gives a positive response.
    taps[i + half] = i / (std::sqrt(2.0 * kPi) * sigma * sigma * sigma) * std::exp(-0.5 * i * i / (sigma * sigma));
    moment += i * taps[i + half];
  }
  for (int i = 0; i < 2 * half + 1; ++i)
    kernel.at<float>(0, i) = static_cast<float>(taps[i] / moment);
  return kernel;
}

void requireIntegral(detail::BmaFrameData& d, int which)
{
  if (!d.integral[which].empty())
    return;
  if (which == kIntensity)
    cv::integral(d.gray, d.integral[which], CV_64F);
  else
    cv::integral(d.statistic, d.integral[which], CV_64F);
}

void requirePixelMaps(detail::BmaFrameData& d)
{
  if (!d.pixel_maps.empty())
    return;
  d.pixel_maps.resize(kPixelMapCount);
  d.pixel_maps[kPixelDisparity] = d.statistic;
  const cv::Mat kernel = gaussianDerivativeKernel(d.options.gradient_sigma_px);
  cv::filter2D(d.statistic, d.pixel_maps[kPixelGradX], CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  cv::filter2D(d.statistic, d.pixel_maps[kPixelGradY], CV_32F, kernel.t(), cv::Point(-1, -1), 0.0,
               cv::BORDER_REPLICATE);
  cv::cartToPolar(d.pixel_maps[kPixelGradX], d.pixel_maps[kPixelGradY], d.pixel_maps[kPixelGradMagnitude],
                  d.pixel_maps[kPixelGradAngle], false);
  const cv::Mat laplacian = (cv::Mat_<float>(3, 3) << 0, 1, 0, 1, -4, 1, 0, 1, 0);
  cv::filter2D(d.statistic, d.pixel_maps[kPixelLaplacian], CV_32F, laplacian, cv::Point(-1, -1), 0.0,
               cv::BORDER_REPLICATE);
}

void requireGabor(detail::BmaFrameData& d)
{
  if (!d.gabor.empty())
    return;
  const int n = d.options.gabor_orientations;
  const double lambda = d.options.gabor_wavelength_px;
  const double sigma = 0.5 * lambda;
  const int half = static_cast<int>(std::ceil(2.0 * sigma));
  cv::Mat gray;
  d.gray.convertTo(gray, CV_32F);
  d.gabor.resize(n);
  for (int o = 0; o < n; ++o) {
    cv::Mat kernel =
        cv::getGaborKernel(cv::Size(2 * half + 1, 2 * half + 1), sigma, o * kPi / n, lambda, 0.5, 0.0, CV_32F);
    kernel -= cv::mean(kernel)[0];  // no response to flat regions
    cv::filter2D(gray, d.gabor[o], CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
    d.gabor[o] = cv::abs(d.gabor[o]);
  }
  d.gabor_strongest.create(d.gray.size(), CV_8UC1);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      int best = 0;
      for (int o = 1; o < n; ++o)
        if (d.gabor[o].at<float>(v, u) > d.gabor[best].at<float>(v, u))
          best = o;
      d.gabor_strongest.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(best);
    }
}

/// The least-squares disparity plane D = a u + b v + c of pixels given by their sums (n, Σu, Σv, ΣD, Σu², Σuv, Σv²,
/// ΣuD, ΣvD, ΣD², in that order), centred; false when they do not determine one.
bool solvePlaneSums(const double* s, double& a, double& b, double& c, double& rms)
{
  const double n = s[0];
  if (n < kMinPlanePixels)
    return false;
  const double mu = s[1] / n, mv = s[2] / n, md = s[3] / n;
  const double uu = s[4] / n - mu * mu, uv = s[5] / n - mu * mv, vv = s[6] / n - mv * mv;
  const double ud = s[7] / n - mu * md, vd = s[8] / n - mv * md, dd = s[9] / n - md * md;
  const double det = uu * vv - uv * uv;
  if (!(det > 1e-9 * std::max(1.0, uu * vv)))
    return false;
  a = (ud * vv - vd * uv) / det;
  b = (vd * uu - ud * uv) / det;
  c = md - a * mu - b * mv;
  rms = std::sqrt(std::max(0.0, dd - a * ud - b * vd));
  return true;
}

/// The tilt from vertical (degrees) of the disparity plane (a, b, c) in the frame's geometry; kNoPlane when it has
/// no metric form.
float planeTiltDeg(const SceneGeometry& g, double a, double b, double c)
{
  // The metric normal lies along (f a, f b, c + a cx + b cy) (docs/frames.md).
  const Eigen::Vector3d w(g.calibration.focal_px * a, g.calibration.focal_px * b,
                          c + a * g.calibration.cx_px + b * g.calibration.cy_px);
  const double tilt = g.ground.tiltFromVerticalDeg(w);
  return std::isfinite(tilt) ? static_cast<float>(tilt) : kNoPlane;
}

void requireHeight(detail::BmaFrameData& d)
{
  if (!d.height_m.empty())
    return;
  const SceneGeometry& g = *d.geometry;
  const double fb = g.calibration.focalBaseline();
  d.height_m.create(d.gray.size(), CV_32FC1);
  for (int v = 0; v < d.height_m.rows; ++v) {
    const float* s = d.statistic.ptr<float>(v);
    float* h = d.height_m.ptr<float>(v);
    for (int u = 0; u < d.height_m.cols; ++u) {
      if (!(s[u] > 0.0f)) {
        h[u] = kNoHeightM;
        continue;
      }
      const double z = fb / s[u];
      const Eigen::Vector3d x((u - g.calibration.cx_px) * z / g.calibration.focal_px,
                              (v - g.calibration.cy_px) * z / g.calibration.focal_px, z);
      h[u] = static_cast<float>(g.ground.heightOf(x));
    }
  }
}

/// The per-pixel geometry maps: height, then for each window its plane fit's RMS residual and tilt.
void requireGeometryMaps(detail::BmaFrameData& d)
{
  if (!d.geometry_maps.empty())
    return;
  requireHeight(d);
  d.geometry_maps.push_back(d.height_m);
  // Integral images of the ten plane-fit sums over the valid pixels, in coordinates centred on the frame.
  const double cu = 0.5 * d.width, cv = 0.5 * d.height;
  cv::Mat sums[10];
  for (cv::Mat& m : sums)
    m = cv::Mat::zeros(d.gray.size(), CV_64FC1);
  for (int v = 0; v < d.height_m.rows; ++v) {
    const float* s = d.statistic.ptr<float>(v);
    for (int u = 0; u < d.width; ++u) {
      if (!(s[u] > 0.0f))
        continue;
      const double x = u - cu, y = v - cv, z = s[u];
      const double values[10] = {1.0, x, y, z, x * x, x * y, y * y, x * z, y * z, z * z};
      for (int k = 0; k < 10; ++k)
        sums[k].at<double>(v, u) = values[k];
    }
  }
  cv::Mat integrals[10];
  for (int k = 0; k < 10; ++k)
    cv::integral(sums[k], integrals[k], CV_64F);
  for (const int window : d.options.geometry_windows_px) {
    cv::Mat rms(d.gray.size(), CV_32FC1, cv::Scalar(kNoPlane)), tilt(d.gray.size(), CV_32FC1, cv::Scalar(kNoPlane));
    const int half = window / 2;
    for (int v = 0; v < d.height_m.rows; ++v) {
      const int y0 = std::max(0, v - half), y1 = std::min(d.height_m.rows, v + half + 1);
      const float* s = d.statistic.ptr<float>(v);
      for (int u = 0; u < d.width; ++u) {
        if (!(s[u] > 0.0f))
          continue;
        const int x0 = std::max(0, u - half), x1 = std::min(d.width, u + half + 1);
        double w[10];
        for (int k = 0; k < 10; ++k)
          w[k] = integrals[k].at<double>(y1, x1) - integrals[k].at<double>(y0, x1) - integrals[k].at<double>(y1, x0) +
                 integrals[k].at<double>(y0, x0);
        double a = 0.0, b = 0.0, c = 0.0, r = 0.0;
        if (!solvePlaneSums(w, a, b, c, r))
          continue;
        rms.at<float>(v, u) = static_cast<float>(r);
        // Back from frame-centred coordinates: D = a (u - cu) + b (v - cv) + c.
        tilt.at<float>(v, u) = planeTiltDeg(*d.geometry, a, b, c - a * cu - b * cv);
      }
    }
    d.geometry_maps.push_back(rms);
    d.geometry_maps.push_back(tilt);
  }
}

Table computeGeometry(detail::BmaFrameData& d, const AggregateLevel& level)
{
  requireHeight(d);
  const int count = level.size();
  std::vector<std::array<double, 10>> sums(count, std::array<double, 10>{});
  std::vector<double> height_sum(count, 0.0);
  std::vector<float> height_min(count, std::numeric_limits<float>::infinity()), height_max(count, -height_min[0]);
  const int* node = level.node_of_pixel.ptr<int>();
  const double cu = 0.5 * d.width, cv = 0.5 * d.height;
  for (int v = 0, p = 0; v < d.height_m.rows; ++v) {
    const float* s = d.statistic.ptr<float>(v);
    const float* h = d.height_m.ptr<float>(v);
    for (int u = 0; u < d.width; ++u, ++p) {
      if (!(s[u] > 0.0f))
        continue;
      const int a = node[p];
      const double x = u - cu, y = v - cv, z = s[u];
      std::array<double, 10>& t = sums[a];
      t[0] += 1.0, t[1] += x, t[2] += y, t[3] += z, t[4] += x * x, t[5] += x * y, t[6] += y * y;
      t[7] += x * z, t[8] += y * z, t[9] += z * z;
      height_sum[a] += h[u];
      height_min[a] = std::min(height_min[a], h[u]);
      height_max[a] = std::max(height_max[a], h[u]);
    }
  }
  Table t(kGeometryCount, std::vector<float>(count));
  for (int a = 0; a < count; ++a) {
    const double valid = sums[a][0];
    t[kValidShare][a] = static_cast<float>(valid / level.mass[a]);
    double pa = 0.0, pb = 0.0, pc = 0.0, rms = 0.0;
    const bool plane = solvePlaneSums(sums[a].data(), pa, pb, pc, rms);
    t[kPlaneRms][a] = plane ? static_cast<float>(rms) : kNoPlane;
    t[kPlaneTilt][a] = plane ? planeTiltDeg(*d.geometry, pa, pb, pc - pa * cu - pb * cv) : kNoPlane;
    t[kHeightMean][a] = valid > 0.0 ? static_cast<float>(height_sum[a] / valid) : kNoHeightM;
    t[kHeightMin][a] = valid > 0.0 ? height_min[a] : kNoHeightM;
    t[kHeightMax][a] = valid > 0.0 ? height_max[a] : kNoHeightM;
  }
  return t;
}

/// The statistic of hierarchy \p h at pixel index p.
float statisticAt(const detail::BmaFrameData& d, int h, int p)
{
  return h == kIntensity ? static_cast<float>(d.gray.ptr<std::uint8_t>()[p]) : d.statistic.ptr<float>()[p];
}

int histogramBin(const BmaFeatures::Options& o, int h, float s)
{
  if (h == kIntensity)
    return std::min(o.intensity_bins - 1, static_cast<int>(s) * o.intensity_bins / 256);
  const int bin = static_cast<int>(std::floor(s / o.max_histogram_disparity_px * o.disparity_bins));
  return std::clamp(bin, 0, o.disparity_bins - 1);
}

const Boxes& requireBoxes(detail::BmaFrameData& d, int h, int l)
{
  const auto key = std::make_pair(h, l);
  auto found = d.boxes.find(key);
  if (found != d.boxes.end())
    return found->second;
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  const int count = level.size();
  Boxes b{std::vector<int>(count, d.width), std::vector<int>(count, -1), std::vector<int>(count, d.height),
          std::vector<int>(count, -1)};
  const int* node = level.node_of_pixel.ptr<int>();
  for (int v = 0, p = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u, ++p) {
      const int a = node[p];
      b.x0[a] = std::min(b.x0[a], u);
      b.x1[a] = std::max(b.x1[a], u);
      b.y0[a] = std::min(b.y0[a], v);
      b.y1[a] = std::max(b.y1[a], v);
    }
  return d.boxes.emplace(key, std::move(b)).first->second;
}

Table computeBase(detail::BmaFrameData& d, int h, int l)
{
  const AggregateLevel& level = d.hierarchies[h].levels[l];
  const Boxes& box = requireBoxes(d, h, l);
  const int count = level.size();
  std::vector<double> s1(count, 0.0), s2(count, 0.0), s3(count, 0.0), x1(count, 0.0), y1(count, 0.0), x2(count, 0.0),
      y2(count, 0.0), xy(count, 0.0);
  const int* node = level.node_of_pixel.ptr<int>();
  for (int v = 0, p = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u, ++p) {
      const int a = node[p];
      const double s = statisticAt(d, h, p);
      s1[a] += s;
      s2[a] += s * s;
      s3[a] += s * s * s;
      x1[a] += u;
      y1[a] += v;
      x2[a] += static_cast<double>(u) * u;
      y2[a] += static_cast<double>(v) * v;
      xy[a] += static_cast<double>(u) * v;
    }
  const double area = static_cast<double>(d.width) * d.height;
  Table t(kBaseCount, std::vector<float>(count));
  for (int a = 0; a < count; ++a) {
    const double m = level.mass[a];
    const double mean = s1[a] / m;
    const double e2 = s2[a] / m, e3 = s3[a] / m;
    const double mx = x1[a] / m, my = y1[a] / m;
    const double vx = std::max(0.0, x2[a] / m - mx * mx), vy = std::max(0.0, y2[a] / m - my * my);
    const double cxy = xy[a] / m - mx * my;
    const double w = box.x1[a] - box.x0[a] + 1.0, hgt = box.y1[a] - box.y0[a] + 1.0;
    // Eigenvalues of the 2×2 spatial covariance.
    const double half_trace = 0.5 * (vx + vy);
    const double root = std::sqrt(std::max(0.0, 0.25 * (vx - vy) * (vx - vy) + cxy * cxy));
    const double l1 = half_trace + root, l2 = std::max(0.0, half_trace - root);
    t[kBaseMean][a] = static_cast<float>(mean);
    t[kBaseM2][a] = static_cast<float>(std::max(0.0, e2 - mean * mean));
    t[kBaseM3][a] = static_cast<float>(e3 - 3.0 * mean * e2 + 2.0 * mean * mean * mean);
    t[kBaseX][a] = static_cast<float>(mx / d.width);
    t[kBaseY][a] = static_cast<float>(my / d.height);
    t[kBaseMx2][a] = static_cast<float>(vx / (static_cast<double>(d.width) * d.width));
    t[kBaseMy2][a] = static_cast<float>(vy / (static_cast<double>(d.height) * d.height));
    t[kBaseElongation][a] = static_cast<float>(hgt / w);
    t[kBaseRectangularity][a] = static_cast<float>((w * hgt - m) / (w * hgt));
    t[kBasePcaL1][a] = static_cast<float>(l1 / area);
    t[kBasePcaL2][a] = static_cast<float>(l2 / area);
    t[kBasePcaRatio][a] = static_cast<float>(l1 > 0.0 ? l2 / l1 : 1.0);
    t[kBasePcaCov][a] = static_cast<float>(cxy / area);
    t[kBaseMass][a] = static_cast<float>(m / area);
    t[kBaseNeighbours][a] = static_cast<float>(level.neighbourCount(a));
  }
  return t;
}

Table computeContext(const AggregateLevel& level)
{
  const int count = level.size();
  Table t(3, std::vector<float>(count, 0.0f));
  for (int a = 0; a < count; ++a) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0, sum = 0.0;
    for (int k = level.neighbour_offsets[a]; k < level.neighbour_offsets[a + 1]; ++k) {
      const double dist = std::abs(level.statistic[a] - level.statistic[level.neighbours[k]]);
      lo = std::min(lo, dist);
      hi = std::max(hi, dist);
      sum += dist;
    }
    const int n = level.neighbourCount(a);
    if (n > 0) {
      t[0][a] = static_cast<float>(lo);
      t[1][a] = static_cast<float>(hi);
      t[2][a] = static_cast<float>(sum / n);
    }
  }
  return t;
}

/// Histograms over each aggregate's pixels of a per-pixel bin index; bins per column, normalised by the mass (Eq. 4).
template <class BinOf>
Table histogramTable(const detail::BmaFrameData& d, const AggregateLevel& level, int bins, BinOf bin_of)
{
  Table t(bins, std::vector<float>(level.size(), 0.0f));
  const int* node = level.node_of_pixel.ptr<int>();
  const int n = d.width * d.height;
  for (int p = 0; p < n; ++p)
    t[bin_of(p)][node[p]] += 1.0f;
  for (int b = 0; b < bins; ++b)
    for (int a = 0; a < level.size(); ++a)
      t[b][a] /= static_cast<float>(level.mass[a]);
  return t;
}

/// Per-aggregate means of per-pixel maps.
Table meanTable(const detail::BmaFrameData& d, const AggregateLevel& level, const std::vector<const cv::Mat*>& maps)
{
  Table t(maps.size(), std::vector<float>(level.size(), 0.0f));
  const int* node = level.node_of_pixel.ptr<int>();
  const int n = d.width * d.height;
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const float* values = maps[m]->ptr<float>();
    std::vector<double> sum(level.size(), 0.0);
    for (int p = 0; p < n; ++p)
      sum[node[p]] += values[p];
    for (int a = 0; a < level.size(); ++a)
      t[m][a] = static_cast<float>(sum[a] / level.mass[a]);
  }
  return t;
}

Table computeRelHaar(detail::BmaFrameData& d, int h, int l)
{
  requireIntegral(d, h);
  const Boxes& box = requireBoxes(d, h, l);
  const int count = d.hierarchies[h].levels[l].size();
  const int shapes[3] = {kEdgeH, kEdgeV, kCentre};
  Table t(3, std::vector<float>(count));
  for (int a = 0; a < count; ++a)
    for (int s = 0; s < 3; ++s)
      t[s][a] =
          static_cast<float>(haarValue(d.integral[h], shapes[s], box.x0[a], box.y0[a], box.x1[a] + 1, box.y1[a] + 1));
  return t;
}

Table computeGabor(detail::BmaFrameData& d, const AggregateLevel& level)
{
  requireGabor(d);
  const int n = d.options.gabor_orientations;
  std::vector<const cv::Mat*> maps;
  for (const cv::Mat& m : d.gabor)
    maps.push_back(&m);
  Table t = meanTable(d, level, maps);
  const std::uint8_t* strongest = d.gabor_strongest.ptr<std::uint8_t>();
  Table hist = histogramTable(d, level, n, [&](int p) { return strongest[p]; });
  for (auto& column : hist)
    t.push_back(std::move(column));
  return t;
}

Table computeColor(const detail::BmaFrameData& d, const AggregateLevel& level)
{
  std::vector<cv::Mat> channels;
  cv::split(d.lab, channels);
  cv::Mat a, b;
  channels[1].convertTo(a, CV_32F);
  channels[2].convertTo(b, CV_32F);
  Table t = meanTable(d, level, {&a, &b});
  const int bins = d.options.color_bins;
  for (int c = 1; c <= 2; ++c) {
    const std::uint8_t* values = channels[c].ptr<std::uint8_t>();
    Table hist = histogramTable(d, level, bins, [&](int p) { return values[p] * bins / 256; });
    for (auto& column : hist)
      t.push_back(std::move(column));
  }
  return t;
}

Table computeGradient(detail::BmaFrameData& d, const AggregateLevel& level)
{
  requirePixelMaps(d);
  const cv::Mat& gx = d.pixel_maps[kPixelGradX];
  const cv::Mat& gy = d.pixel_maps[kPixelGradY];
  const cv::Mat& lap = d.pixel_maps[kPixelLaplacian];
  cv::Mat abs_lap = cv::abs(lap);
  Table means = meanTable(d, level, {&gx, &gy, &lap, &abs_lap});
  const int count = level.size();
  std::vector<float> lo_x(count, std::numeric_limits<float>::infinity()), hi_x(count, -lo_x[0]), lo_y = lo_x,
                                                                                                 hi_y = hi_x;
  const int* node = level.node_of_pixel.ptr<int>();
  const float* px = gx.ptr<float>();
  const float* py = gy.ptr<float>();
  for (int p = 0; p < d.width * d.height; ++p) {
    const int a = node[p];
    lo_x[a] = std::min(lo_x[a], px[p]);
    hi_x[a] = std::max(hi_x[a], px[p]);
    lo_y[a] = std::min(lo_y[a], py[p]);
    hi_y[a] = std::max(hi_y[a], py[p]);
  }
  Table t(kGradientCount, std::vector<float>(count));
  for (int a = 0; a < count; ++a) {
    t[kGradXMean][a] = means[0][a];
    t[kGradYMean][a] = means[1][a];
    t[kGradXRange][a] = hi_x[a] - lo_x[a];
    t[kGradYRange][a] = hi_y[a] - lo_y[a];
    t[kGradMagnitude][a] = std::hypot(means[0][a], means[1][a]);
    t[kGradAngle][a] = std::atan2(means[1][a], means[0][a]);
    t[kLaplacianMean][a] = means[2][a];
    t[kLaplacianAbsMean][a] = means[3][a];
  }
  return t;
}

const Table& requireTable(detail::BmaFrameData& d, int h, int level, int group)
{
  const auto key = std::make_tuple(h, level, group);
  auto found = d.tables.find(key);
  if (found != d.tables.end())
    return found->second;
  const AggregateLevel& agg = d.hierarchies[h].levels[level];
  Table t;
  switch (group) {
    case kBase:
      t = computeBase(d, h, level);
      break;
    case kContext:
      t = computeContext(agg);
      break;
    case kHistogram: {
      const int bins = h == kIntensity ? d.options.intensity_bins : d.options.disparity_bins;
      t = histogramTable(d, agg, bins, [&](int p) { return histogramBin(d.options, h, statisticAt(d, h, p)); });
      break;
    }
    case kRelHaar:
      t = computeRelHaar(d, h, level);
      break;
    case kGabor:
      t = computeGabor(d, agg);
      break;
    case kColor:
      t = computeColor(d, agg);
      break;
    case kGradient:
      t = computeGradient(d, agg);
      break;
    case kGeometry:
      t = computeGeometry(d, agg);
      break;
    default:
      break;
  }
  return d.tables.emplace(key, std::move(t)).first->second;
}

/// Makes sure everything \p r reads exists.
void prepareRecipe(detail::BmaFrameData& d, const Recipe& r)
{
  switch (r.kind) {
    case Kind::Patch:
      requireIntegral(d, r.hierarchy);
      break;
    case Kind::PixelMap:
      requirePixelMaps(d);
      break;
    case Kind::GeometryMap:
      requireGeometryMaps(d);
      break;
    case Kind::Aggregate:
      requireTable(d, r.hierarchy, r.level, r.group);
      break;
    default:
      break;
  }
}

/// Writes recipe \p r's values at \p pixels into column \p j of \p out. Everything it reads has been prepared.
void fillColumn(detail::BmaFrameData& d, const Recipe& r, const std::vector<int>& pixels, cv::Mat& out, int j)
{
  const std::size_t step = out.step1();
  float* o = out.ptr<float>() + j;
  const std::size_t n = pixels.size();
  switch (r.kind) {
    case Kind::PointX: {
      const float scale = d.width > 1 ? 1.0f / static_cast<float>(d.width - 1) : 0.0f;
      for (std::size_t i = 0; i < n; ++i)
        o[i * step] = static_cast<float>(pixels[i] % d.width) * scale;
      break;
    }
    case Kind::PointY: {
      const float scale = d.height > 1 ? 1.0f / static_cast<float>(d.height - 1) : 0.0f;
      for (std::size_t i = 0; i < n; ++i)
        o[i * step] = static_cast<float>(pixels[i] / d.width) * scale;
      break;
    }
    case Kind::Patch: {
      const cv::Mat& integral = d.integral[r.hierarchy];
      for (std::size_t i = 0; i < n; ++i) {
        const int x0 = pixels[i] % d.width - r.side / 2, y0 = pixels[i] / d.width - r.side / 2;
        o[i * step] = static_cast<float>(haarValue(integral, r.column, x0, y0, x0 + r.side, y0 + r.side));
      }
      break;
    }
    case Kind::PixelMap: {
      const float* map = d.pixel_maps[r.column].ptr<float>();
      for (std::size_t i = 0; i < n; ++i)
        o[i * step] = map[pixels[i]];
      break;
    }
    case Kind::GeometryMap: {
      const float* map = d.geometry_maps[r.column].ptr<float>();
      for (std::size_t i = 0; i < n; ++i)
        o[i * step] = map[pixels[i]];
      break;
    }
    case Kind::Aggregate: {
      const float* column = d.tables.find(std::make_tuple(r.hierarchy, r.level, r.group))->second[r.column].data();
      const int* node = d.hierarchies[r.hierarchy].levels[r.level].node_of_pixel.ptr<int>();
      for (std::size_t i = 0; i < n; ++i)
        o[i * step] = column[node[pixels[i]]];
      break;
    }
  }
}

}  // namespace

BmaFrame::BmaFrame(std::unique_ptr<detail::BmaFrameData> data) : data_(std::move(data)) {}
BmaFrame::~BmaFrame() = default;
BmaFrame::BmaFrame(BmaFrame&&) noexcept = default;
BmaFrame& BmaFrame::operator=(BmaFrame&&) noexcept = default;
int BmaFrame::width() const
{
  return data_->width;
}
int BmaFrame::height() const
{
  return data_->height;
}
const AggregateHierarchy& BmaFrame::intensityHierarchy() const
{
  return data_->hierarchies[kIntensity];
}
const AggregateHierarchy& BmaFrame::disparityHierarchy() const
{
  return data_->hierarchies[kDisparity];
}
const cv::Mat& BmaFrame::validDisparity() const
{
  return data_->valid;
}

void BmaFeatures::Options::validate() const
{
  intensity_aggregation.validate();
  disparity_aggregation.validate();
  if (intensity_aggregation.levels != disparity_aggregation.levels)
    throw InputError("BmaFeatures::Options: the intensity and disparity hierarchies must have the same height (§3.2)");
  if (patch_sides_px.empty())
    throw InputError("BmaFeatures::Options: patch_sides_px is empty");
  for (const int side : patch_sides_px)
    if (side < 2 || side > 1024)
      throw InputError("BmaFeatures::Options: patch side " + std::to_string(side) + " px outside 2-1024");
  if (intensity_bins < 2 || intensity_bins > 256 || disparity_bins < 2 || disparity_bins > 256)
    throw InputError("BmaFeatures::Options: histogram bins must be 2-256");
  if (!(max_histogram_disparity_px > 0.0) || !std::isfinite(max_histogram_disparity_px))
    throw InputError("BmaFeatures::Options: max_histogram_disparity_px must be positive");
  if (gabor_orientations < 1 || gabor_orientations > 16)
    throw InputError("BmaFeatures::Options: gabor_orientations must be 1-16");
  if (!(gabor_wavelength_px >= 2.0 && gabor_wavelength_px <= 64.0))
    throw InputError("BmaFeatures::Options: gabor_wavelength_px must be 2-64");
  if (!(gradient_sigma_px >= 0.3 && gradient_sigma_px <= 16.0))
    throw InputError("BmaFeatures::Options: gradient_sigma_px must be 0.3-16");
  if (color_bins < 2 || color_bins > 64)
    throw InputError("BmaFeatures::Options: color_bins must be 2-64");
  for (const int window : geometry_windows_px)
    if (window < 3 || window > 101 || window % 2 == 0)
      throw InputError("BmaFeatures::Options: geometry window " + std::to_string(window) + " px must be odd, 3-101");
}

BmaFeatures::Options BmaFeatures::Options::defaults()
{
  return Options{};
}

BmaFeatures::BmaFeatures() : BmaFeatures(Options::defaults()) {}

BmaFeatures::BmaFeatures(const Options& options) : options_(options)
{
  options_.validate();
  // The catalogue: specs_ and, in the same order, the recipes prepare() hands to each frame.
  std::vector<Recipe> recipes;
  const auto add = [&](std::string name, FeatureSource source, bool uses_disparity, int level, const Recipe& r) {
    specs_.push_back(FeatureSpec{std::move(name), source, uses_disparity, level});
    recipes.push_back(r);
  };
  add("point.x", FeatureSource::Pixel, false, -1, Recipe{Kind::PointX});
  add("point.y", FeatureSource::Pixel, false, -1, Recipe{Kind::PointY});
  for (int h : {kIntensity, kDisparity})
    for (const int side : options_.patch_sides_px)
      for (int shape = kMean; shape <= kChecker; ++shape)
        add(std::string("patch.") + (h == kIntensity ? "int" : "disp") + ".s" + std::to_string(side) + "." +
                kHaarNames[shape],
            FeatureSource::Pixel, h == kDisparity, -1, Recipe{Kind::Patch, h, -1, kBase, shape, side});
  for (int m = 0; m < kPixelMapCount; ++m)
    add(std::string("pixel.disp.") + kPixelMapNames[m], FeatureSource::Pixel, true, -1,
        Recipe{Kind::PixelMap, kDisparity, -1, kBase, m});
  if (options_.geometry) {
    add("pixel.height", FeatureSource::Pixel, true, -1, Recipe{Kind::GeometryMap, kDisparity, -1, kBase, 0});
    for (std::size_t w = 0; w < options_.geometry_windows_px.size(); ++w) {
      const std::string side = std::to_string(options_.geometry_windows_px[w]);
      const int map = 1 + 2 * static_cast<int>(w);
      add("pixel.plane_rms.w" + side, FeatureSource::Pixel, true, -1,
          Recipe{Kind::GeometryMap, kDisparity, -1, kBase, map});
      add("pixel.tilt.w" + side, FeatureSource::Pixel, true, -1,
          Recipe{Kind::GeometryMap, kDisparity, -1, kBase, map + 1});
    }
  }

  const int levels = options_.intensity_aggregation.levels;
  for (int h : {kIntensity, kDisparity}) {
    const std::string prefix = h == kIntensity ? "int" : "disp";
    const FeatureSource source = h == kIntensity ? FeatureSource::Intensity : FeatureSource::Disparity;
    for (int l = 0; l < levels; ++l) {
      const std::string at = prefix + ".L" + std::to_string(l + 1) + ".";
      const auto column = [&](const std::string& name, int group, int c) {
        add(at + name, source, h == kDisparity, l, Recipe{Kind::Aggregate, h, l, group, c});
      };
      for (int c = 0; c < kBaseCount; ++c)
        column(kBaseNames[c], kBase, c);
      column("context.min", kContext, 0);
      column("context.max", kContext, 1);
      column("context.mean", kContext, 2);
      const int bins = h == kIntensity ? options_.intensity_bins : options_.disparity_bins;
      for (int b = 0; b < bins; ++b)
        column("hist." + std::to_string(b), kHistogram, b);
      column("rel_haar.edge_h", kRelHaar, 0);
      column("rel_haar.edge_v", kRelHaar, 1);
      column("rel_haar.centre", kRelHaar, 2);
      if (h == kIntensity) {
        for (int o = 0; o < options_.gabor_orientations; ++o)
          column("gabor.mean." + std::to_string(o), kGabor, o);
        for (int o = 0; o < options_.gabor_orientations; ++o)
          column("gabor.hist." + std::to_string(o), kGabor, options_.gabor_orientations + o);
        if (options_.geometry)
          for (int c = 0; c < kGeometryCount; ++c)
            add(at + kGeometryNames[c], source, true, l, Recipe{Kind::Aggregate, h, l, kGeometry, c});
        if (options_.color) {
          column("lab_a.mean", kColor, 0);
          column("lab_b.mean", kColor, 1);
          for (int c = 0; c < 2; ++c)
            for (int b = 0; b < options_.color_bins; ++b)
              column(std::string(c == 0 ? "lab_a" : "lab_b") + ".hist." + std::to_string(b), kColor,
                     2 + c * options_.color_bins + b);
        }
      } else {
        for (int c = 0; c < kGradientCount; ++c)
          column(kGradientNames[c], kGradient, c);
      }
    }
  }
  recipes_ = std::make_shared<const detail::BmaRecipes>(detail::BmaRecipes{std::move(recipes)});
  for (std::size_t i = 0; i < specs_.size(); ++i)
    if (!specs_[i].uses_disparity)
      image_ids_.push_back(static_cast<int>(i));
}

int BmaFeatures::idOf(const std::string& name) const
{
  for (std::size_t i = 0; i < specs_.size(); ++i)
    if (specs_[i].name == name)
      return static_cast<int>(i);
  return -1;
}

BmaFrame BmaFeatures::prepare(const cv::Mat& image, const cv::Mat& disparity_px,
                              const std::optional<SceneGeometry>& geometry) const
{
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
    throw InputError("BmaFeatures::prepare: the image must be a non-empty CV_8UC1 or CV_8UC3 (BGR) image");
  if (disparity_px.type() != CV_32FC1 || disparity_px.size() != image.size())
    throw InputError("BmaFeatures::prepare: the disparity must be CV_32FC1 of the image's size " +
                     std::to_string(image.cols) + "x" + std::to_string(image.rows));
  if (options_.color && image.channels() != 3)
    throw InputError("BmaFeatures::prepare: colour features are on but the image is gray");
  if (geometry)
    geometry->calibration.validate("BmaFeatures::prepare: geometry");
  auto d = std::make_unique<detail::BmaFrameData>();
  d->options = options_;
  d->recipes = recipes_;
  d->width = image.cols;
  d->height = image.rows;
  if (image.channels() == 3) {
    cv::cvtColor(image, d->gray, cv::COLOR_BGR2GRAY);
    if (options_.color)
      cv::cvtColor(image, d->lab, cv::COLOR_BGR2Lab);
  } else {
    d->gray = image.clone();
  }
  d->statistic = MultilevelAggregation::disparityStatistic(disparity_px);
  d->valid = d->statistic > 0.0f;
  d->geometry = geometry;
  if (options_.geometry && !geometry) {
    // Without a valid disparity every geometric feature is undefined anyway: any camera gives the same values.
    if (cv::countNonZero(d->valid) > 0)
      throw InputError("BmaFeatures::prepare: geometric features (height, tilt) are on but no geometry (calibration) "
                       "was given");
    d->geometry = SceneGeometry{StereoCalibration{1.0, 1.0, 0.0, 0.0}, GroundPlane{}};
  }
  d->hierarchies[kIntensity] = MultilevelAggregation(options_.intensity_aggregation).compute(d->gray);
  d->hierarchies[kDisparity] = MultilevelAggregation(options_.disparity_aggregation).compute(d->statistic);
  return BmaFrame(std::move(d));
}

void BmaFeatures::compute(BmaFrame& frame, const std::vector<int>& feature_ids, const std::vector<int>& pixels,
                          cv::Mat& out) const
{
  detail::BmaFrameData& d = *frame.data_;
  const int n = d.width * d.height;
  for (const int id : feature_ids)
    if (id < 0 || id >= static_cast<int>(specs_.size()))
      throw InputError("BmaFeatures::compute: feature id " + std::to_string(id) + " outside 0.." +
                       std::to_string(specs_.size() - 1));
  for (const int p : pixels)
    if (p < 0 || p >= n)
      throw InputError("BmaFeatures::compute: pixel index " + std::to_string(p) + " outside the " +
                       std::to_string(d.width) + "x" + std::to_string(d.height) + " frame");
  if (d.recipes != recipes_)
    throw InputError("BmaFeatures::compute: the frame was prepared by another BmaFeatures");
  out.create(static_cast<int>(pixels.size()), static_cast<int>(feature_ids.size()), CV_32FC1);
  for (std::size_t j = 0; j < feature_ids.size(); ++j) {
    const Recipe& r = d.recipes->list[feature_ids[j]];
    prepareRecipe(d, r);
    fillColumn(d, r, pixels, out, static_cast<int>(j));
  }
}

void BmaFeatures::computeRows(BmaFrame& frame, const std::vector<int>& feature_ids, int row_begin, int row_end,
                              cv::Mat& out) const
{
  if (row_begin < 0 || row_end > frame.height() || row_begin > row_end)
    throw InputError("BmaFeatures::computeRows: rows [" + std::to_string(row_begin) + ", " + std::to_string(row_end) +
                     ") outside the frame's " + std::to_string(frame.height()));
  std::vector<int> pixels(static_cast<std::size_t>(row_end - row_begin) * frame.width());
  for (std::size_t i = 0; i < pixels.size(); ++i)
    pixels[i] = row_begin * frame.width() + static_cast<int>(i);
  compute(frame, feature_ids, pixels, out);
}

}  // namespace facade
