#pragma once
// What BmaFeatures computes a frame's features from (private to libfacade): the feature recipes, the frame's data
// with the maps and per-aggregate tables filled on demand, and the functions that fill them. bma_features.cpp holds
// the catalogue and evaluation, bma_feature_maps.cpp the per-pixel maps, bma_feature_tables.cpp the per-aggregate
// tables.

#include <algorithm>
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "facade/aggregation.h"
#include "facade/bma_features.h"
#include "facade/ground_plane.h"

namespace facade::detail {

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
  kTexture,    // intensity only: structure-tensor energy, coherence and orientation shares per scale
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
// The texture columns of one structure-tensor scale σ; J = G_σ * (∇I ∇Iᵀ), E = J_xx + J_yy.
enum TextureColumn
{
  kTextureEnergy,     // mean sqrt(E): the local gradient RMS, gray levels per pixel
  kTextureCoherence,  // mean sqrt((J_xx - J_yy)² + 4 J_xy²) / (E + ε): 1 for one orientation, 0 for none
  kTextureVertical,   // Σ J_xx / (Σ E + ε n): the share of gradient energy across vertical edges
  kTextureAxis,  // Σ G_σ * (|∇I|² cos 4θ) / (Σ E + ε n): +1 gradients along the axes, -1 diagonal, 0 isotropic
  kTextureCount
};
const char* const kTextureNames[kTextureCount] = {"energy", "coherence", "vertical", "axis"};
// ε of the texture ratios, in (gray levels per pixel)²: flat regions read as no orientation.
constexpr double kTextureEpsilon = 4.0;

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
  std::map<std::tuple<int, int, int>, Table> counts;  // (hierarchy, level, map): histograms' bin counts
};

// ---- per-pixel maps and patch sums (bma_feature_maps.cpp) ----

// Inline: evaluated per pixel for every patch feature.
/// Mean of the statistic over [x0, x1) × [y0, y1) clipped to the frame; \p fallback when nothing is left.
inline double rectMean(const cv::Mat& integral, int x0, int y0, int x1, int y1, double fallback)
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

/// rectMean() of a box known to lie inside the frame (nothing to clip): the same sum and division, the integral
/// image read through its row stride (\p stride doubles).
inline double insideRectMean(const double* integral, std::size_t stride, int x0, int y0, int x1, int y1,
                             double fallback)
{
  if (x1 <= x0 || y1 <= y0)
    return fallback;
  const double* top = integral + static_cast<std::size_t>(y0) * stride;
  const double* bottom = integral + static_cast<std::size_t>(y1) * stride;
  const double sum = bottom[x1] - top[x1] - bottom[x0] + top[x0];
  return sum / (static_cast<double>(x1 - x0) * (y1 - y0));
}

/// A Haar shape on the box [x0, x1) × [y0, y1) from \p mean(x0, y0, x1, y1, fallback), a box mean.
template <class BoxMean>
double haarShape(int shape, int x0, int y0, int x1, int y1, const BoxMean& mean)
{
  const double whole = mean(x0, y0, x1, y1, 0.0);
  const int xm = (x0 + x1) / 2, ym = (y0 + y1) / 2;
  const int x13 = x0 + (x1 - x0) / 3, x23 = x1 - (x1 - x0) / 3;
  const int y13 = y0 + (y1 - y0) / 3, y23 = y1 - (y1 - y0) / 3;
  switch (shape) {
    case kMean:
      return whole;
    case kEdgeH:
      return mean(x0, y0, x1, ym, whole) - mean(x0, ym, x1, y1, whole);
    case kEdgeV:
      return mean(x0, y0, xm, y1, whole) - mean(xm, y0, x1, y1, whole);
    case kLineH:
      return mean(x0, y13, x1, y23, whole) - whole;
    case kLineV:
      return mean(x13, y0, x23, y1, whole) - whole;
    case kChecker:
      return 0.5 * (mean(x0, y0, xm, ym, whole) + mean(xm, ym, x1, y1, whole) - mean(xm, y0, x1, ym, whole) -
                    mean(x0, ym, xm, y1, whole));
    case kCentre:
      return mean(x13, y13, x23, y23, whole) - whole;
    default:
      return 0.0;
  }
}

/// A Haar shape on the box [x0, x1) × [y0, y1) (which may stick out of the frame).
inline double haarValue(const cv::Mat& integral, int shape, int x0, int y0, int x1, int y1)
{
  return haarShape(shape, x0, y0, x1, y1, [&](int a0, int b0, int a1, int b1, double fallback) {
    return rectMean(integral, a0, b0, a1, b1, fallback);
  });
}

/// Eq. 8 sampled on [-3σ, 3σ], as a correlation kernel scaled so that a ramp of slope a gives exactly a.
cv::Mat gaussianDerivativeKernel(double sigma);

void requireIntegral(detail::BmaFrameData& d, int which);

void requirePixelMaps(detail::BmaFrameData& d);

void requireGabor(detail::BmaFrameData& d);

/// The gray image's gradient products g_x², g_y², g_x g_y and |∇I|² cos 4θ (Sobel, gray levels per pixel), CV_32F:
/// what the texture features' structure tensor smooths.
std::array<cv::Mat, 4> textureProducts(const detail::BmaFrameData& d);

/// \p products smoothed by a Gaussian of \p sigma px (J_xx, J_yy, J_xy and the axis term), into \p smoothed.
void smoothTexture(const std::array<cv::Mat, 4>& products, double sigma, std::array<cv::Mat, 4>& smoothed);

/// The least-squares disparity plane D = a u + b v + c of pixels given by their sums (n, Σu, Σv, ΣD, Σu², Σuv, Σv²,
/// ΣuD, ΣvD, ΣD², in that order), centred; false when they do not determine one.
bool solvePlaneSums(const double* s, double& a, double& b, double& c, double& rms);

/// The tilt from vertical (degrees) of the disparity plane (a, b, c) in the frame's geometry; kNoPlane when it has
/// no metric form.
float planeTiltDeg(const SceneGeometry& g, double a, double b, double c);

void requireHeight(detail::BmaFrameData& d);

/// The per-pixel geometry maps: height, then for each window its plane fit's RMS residual and tilt.
void requireGeometryMaps(detail::BmaFrameData& d);

// ---- per-aggregate tables (bma_feature_tables.cpp) ----

/// The table of \p group for level \p level of hierarchy \p h, computed the first time it is asked for.
const Table& requireTable(detail::BmaFrameData& d, int h, int level, int group);

}  // namespace facade::detail
