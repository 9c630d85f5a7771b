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

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bma_frame_data.h"
#include "facade/errors.h"

namespace facade {

namespace {

using namespace detail;  // the recipes and the frame data (bma_frame_data.h)

/// A texture scale in a feature name: "2", "6", "1.5".
std::string scaleName(double sigma)
{
  std::string s = std::to_string(sigma);
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.')
    s.pop_back();
  return s;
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
      // A box inside the frame (most) skips the clipping and is evaluated from its own corner, [0, side)², so that
      // the shape's sub-boxes are the same at every pixel; the row is followed rather than divided out pixel by
      // pixel when the pixels come in order.
      const cv::Mat& integral = d.integral[r.hierarchy];
      const double* table = integral.ptr<double>();
      const std::size_t stride = integral.step1();
      const double* corner = table;
      const auto inside = [&](int a0, int b0, int a1, int b1, double fallback) {
        return insideRectMean(corner, stride, a0, b0, a1, b1, fallback);
      };
      const int half = r.side / 2;
      int row = -1, row_start = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const int p = pixels[i];
        if (row < 0 || p < row_start || p >= row_start + d.width) {
          row = p / d.width;
          row_start = row * d.width;
        }
        const int x0 = p - row_start - half, y0 = row - half;
        const int x1 = x0 + r.side, y1 = y0 + r.side;
        if (x0 >= 0 && y0 >= 0 && x1 <= d.width && y1 <= d.height) {
          corner = table + static_cast<std::size_t>(y0) * stride + static_cast<std::size_t>(x0);
          o[i * step] = static_cast<float>(haarShape(r.column, 0, 0, r.side, r.side, inside));
        } else {
          o[i * step] = static_cast<float>(haarValue(integral, r.column, x0, y0, x1, y1));
        }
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
  if (texture && (texture_scales_px.empty() || texture_scales_px.size() > 8))
    throw InputError("BmaFeatures::Options: texture_scales_px needs 1-8 scales");
  for (const double sigma : texture_scales_px)
    if (!(sigma >= 0.5 && sigma <= 64.0))
      throw InputError("BmaFeatures::Options: texture scale " + std::to_string(sigma) + " px outside 0.5-64");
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
        if (options_.texture)
          for (std::size_t k = 0; k < options_.texture_scales_px.size(); ++k)
            for (int c = 0; c < kTextureCount; ++c)
              column("texture.s" + scaleName(options_.texture_scales_px[k]) + "." + kTextureNames[c], kTexture,
                     static_cast<int>(k) * kTextureCount + c);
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
      throw InputError(
          "BmaFeatures::prepare: geometric features (height, tilt) are on but no geometry (calibration) "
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

BmaFeatures::AggregateColumn BmaFeatures::aggregateColumn(BmaFrame& frame, int id) const
{
  detail::BmaFrameData& d = *frame.data_;
  if (id < 0 || id >= static_cast<int>(specs_.size()))
    throw InputError("BmaFeatures::aggregateColumn: feature id " + std::to_string(id) + " outside 0.." +
                     std::to_string(specs_.size() - 1));
  if (d.recipes != recipes_)
    throw InputError("BmaFeatures::aggregateColumn: the frame was prepared by another BmaFeatures");
  const Recipe& r = d.recipes->list[static_cast<std::size_t>(id)];
  AggregateColumn column;
  if (r.kind != Kind::Aggregate)
    return column;
  const detail::Table& table = detail::requireTable(d, r.hierarchy, r.level, r.group);
  const AggregateLevel& level = d.hierarchies[r.hierarchy].levels[static_cast<std::size_t>(r.level)];
  column.values = table[static_cast<std::size_t>(r.column)].data();
  column.node_of_pixel = level.node_of_pixel.ptr<int>();
  column.aggregates = level.size();
  column.hierarchy = r.hierarchy;
  column.level = r.level;
  return column;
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
