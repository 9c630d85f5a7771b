#include "facade/bma_features.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/ground_plane.h"
#include "facade/synthetic_scene.h"

namespace facade {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::vector<int> allPixels(int width, int height)
{
  std::vector<int> pixels(static_cast<std::size_t>(width) * height);
  std::iota(pixels.begin(), pixels.end(), 0);
  return pixels;
}

/// The value of feature \p name at pixel (u, v).
float valueOf(const BmaFeatures& features, BmaFrame& frame, const std::string& name, int u, int v)
{
  const int id = features.idOf(name);
  EXPECT_GE(id, 0) << name;
  cv::Mat out;
  features.compute(frame, {id}, {v * frame.width() + u}, out);
  return out.at<float>(0, 0);
}

TEST(BmaFeatures, EveryFeatureHasAUniqueNameAndTheImageSetNeedsNoDisparity)
{
  const BmaFeatures features;
  std::set<std::string> names;
  for (const FeatureSpec& spec : features.specs()) {
    EXPECT_TRUE(names.insert(spec.name).second) << spec.name << " twice";
    EXPECT_EQ(spec.uses_disparity, spec.name.find("disp") != std::string::npos) << spec.name;
    EXPECT_EQ(spec.level >= 0, spec.source != FeatureSource::Pixel) << spec.name;
  }
  for (const int id : features.imageFeatureIds())
    EXPECT_FALSE(features.specs()[id].uses_disparity);
  const int levels = features.options().intensity_aggregation.levels;
  for (int l = 1; l <= levels; ++l)
    for (const char* name : {"mean", "m2", "m3", "hist.0", "elongation", "rectangularity", "pca.l1", "pca.ratio",
                             "rel_haar.edge_h", "context.min", "context.max", "context.mean", "mass", "neighbours"}) {
      EXPECT_GE(features.idOf("int.L" + std::to_string(l) + "." + name), 0) << name;
      EXPECT_GE(features.idOf("disp.L" + std::to_string(l) + "." + name), 0) << name;
    }
  EXPECT_GE(features.idOf("int.L2.gabor.hist.3"), 0);
  EXPECT_GE(features.idOf("disp.L2.grad_x.range"), 0);
  EXPECT_GE(features.idOf("disp.L2.laplacian.mean"), 0);
  EXPECT_GE(features.idOf("patch.int.s16.checker"), 0);
  EXPECT_GE(features.idOf("patch.disp.s32.edge_v"), 0);
  EXPECT_EQ(features.idOf("int.L2.lab_a.mean"), -1);  // colour is off by default
  EXPECT_EQ(features.idOf("no such feature"), -1);

  BmaFeatures::Options color = BmaFeatures::Options::defaults();
  color.color = true;
  EXPECT_GE(BmaFeatures(color).idOf("int.L1.lab_b.hist.3"), 0);
}

TEST(BmaFeatures, APlaneHasConstantGradientAndZeroLaplacian)
{
  // D = 20 + 0.5 u + 0.25 v: Eq. 8's kernel is scaled so that a ramp of slope a reads a.
  const int w = 48, h = 32;
  cv::Mat disparity(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      disparity.at<float>(v, u) = 20.0f + 0.5f * u + 0.25f * v;
  const cv::Mat gray(h, w, CV_8UC1, cv::Scalar(90));
  for (const double sigma : {1.0, 1.5, 2.5}) {
    BmaFeatures::Options options = BmaFeatures::Options::defaults();
    options.gradient_sigma_px = sigma;
    const BmaFeatures features(options);
    BmaFrame frame = features.prepare(gray, disparity);
    const int margin = static_cast<int>(std::ceil(3.0 * sigma)) + 1;
    for (int v = margin; v < h - margin; v += 3)
      for (int u = margin; u < w - margin; u += 5) {
        EXPECT_NEAR(valueOf(features, frame, "pixel.disp.grad_x", u, v), 0.5f, 1e-4);
        EXPECT_NEAR(valueOf(features, frame, "pixel.disp.grad_y", u, v), 0.25f, 1e-4);
        EXPECT_NEAR(valueOf(features, frame, "pixel.disp.grad_magnitude", u, v), std::hypot(0.5, 0.25), 1e-4);
        EXPECT_NEAR(valueOf(features, frame, "pixel.disp.grad_angle", u, v), std::atan2(0.25, 0.5), 1e-4);
        EXPECT_NEAR(valueOf(features, frame, "pixel.disp.laplacian", u, v), 0.0f, 1e-4);
        EXPECT_NEAR(valueOf(features, frame, "pixel.disp.value", u, v), 20.0f + 0.5f * u + 0.25f * v, 1e-4);
      }
  }
}

TEST(BmaFeatures, PointAndPatchFeaturesHaveTheirHandComputedValues)
{
  // Left half 0, right half 100: a vertical edge at u = 8.
  cv::Mat gray(16, 16, CV_8UC1, cv::Scalar(0));
  gray.colRange(8, 16).setTo(100);
  const cv::Mat disparity(16, 16, CV_32FC1, cv::Scalar(kNaN));
  const BmaFeatures features;
  BmaFrame frame = features.prepare(gray, disparity);
  EXPECT_EQ(valueOf(features, frame, "point.x", 0, 5), 0.0f);
  EXPECT_EQ(valueOf(features, frame, "point.x", 15, 5), 1.0f);
  EXPECT_NEAR(valueOf(features, frame, "point.y", 3, 5), 5.0 / 15.0, 1e-6);
  // The 8-px patch at (8, 8) spans u = 4..11: left half 0, right half 100.
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s8.mean", 8, 8), 50.0f);
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s8.edge_v", 8, 8), -100.0f);
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s8.edge_h", 8, 8), 0.0f);
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s8.checker", 8, 8), 0.0f);
  // Patches that stick out of the frame average what is inside it.
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s8.mean", 15, 15), 100.0f);          // u = 11..15
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s16.mean", 15, 15), 800.0f / 9.0f);  // u = 7..15
  EXPECT_FLOAT_EQ(valueOf(features, frame, "patch.int.s8.mean", 1, 1), 0.0f);
  // All disparity invalid: its statistic is 0 everywhere.
  EXPECT_EQ(valueOf(features, frame, "patch.disp.s8.mean", 8, 8), 0.0f);
  EXPECT_EQ(cv::countNonZero(frame.validDisparity()), 0);
}

TEST(BmaFeatures, AggregateFeaturesFollowTheirDefinitions)
{
  // Every per-aggregate feature recomputed here from its definition (Eqs. 1-7) over the hierarchy's own pixel sets.
  SyntheticSceneGenerator::Options scene_options;
  scene_options.width = 120;
  scene_options.height = 80;
  scene_options.seed = 4;
  const SyntheticScene scene = SyntheticSceneGenerator(scene_options).generate();
  const BmaFeatures features;
  BmaFrame frame = features.prepare(scene.left, scene.disparity);
  const int w = frame.width(), h = frame.height();

  for (const bool disparity : {false, true}) {
    const AggregateHierarchy& hierarchy = disparity ? frame.disparityHierarchy() : frame.intensityHierarchy();
    for (const int l : {0, 2, hierarchy.levelCount() - 1}) {
      const AggregateLevel& level = hierarchy.levels[l];
      const std::string at = std::string(disparity ? "disp" : "int") + ".L" + std::to_string(l + 1) + ".";
      const std::vector<std::string> names = {
          "mean",           "m2",      "m3",   "x",          "y",           "elongation",  "rectangularity", "pca.l1",
          "pca.l2",         "pca.cov", "mass", "neighbours", "context.min", "context.max", "hist.0",         "hist.3",
          "rel_haar.edge_v"};
      std::vector<int> ids;
      for (const std::string& name : names)
        ids.push_back(features.idOf(at + name));
      cv::Mat values;
      features.compute(frame, ids, allPixels(w, h), values);

      // One pixel per aggregate, checked against sums over all of the aggregate's pixels.
      std::vector<int> first(level.size(), -1);
      for (int p = 0; p < w * h; ++p)
        if (first[level.node_of_pixel.ptr<int>()[p]] < 0)
          first[level.node_of_pixel.ptr<int>()[p]] = p;
      for (int a = 0; a < level.size(); a += std::max(1, level.size() / 40)) {
        SCOPED_TRACE(at + " aggregate " + std::to_string(a));
        double m = 0, s1 = 0, s2 = 0, s3 = 0, x = 0, y = 0, xx = 0, yy = 0, xy = 0, bin0 = 0, bin3 = 0;
        int x0 = w, x1 = -1, y0 = h, y1 = -1;
        std::vector<double> statistic(w * h);
        for (int v = 0; v < h; ++v)
          for (int u = 0; u < w; ++u) {
            const float d = scene.disparity.at<float>(v, u);
            const double s = disparity ? (std::isfinite(d) && d > 0 ? d : 0.0) : scene.left.at<std::uint8_t>(v, u);
            statistic[v * w + u] = s;
            if (level.node_of_pixel.at<int>(v, u) != a)
              continue;
            m += 1;
            s1 += s;
            s2 += s * s;
            s3 += s * s * s;
            x += u;
            y += v;
            xx += u * u;
            yy += v * v;
            xy += u * v;
            x0 = std::min(x0, u);
            x1 = std::max(x1, u);
            y0 = std::min(y0, v);
            y1 = std::max(y1, v);
            const int bin = disparity ? std::min(7, static_cast<int>(s / 64.0 * 8)) : static_cast<int>(s) * 8 / 256;
            bin0 += bin == 0;
            bin3 += bin == 3;
          }
        const double mean = s1 / m;
        double m2 = 0, m3 = 0;
        for (int p = 0; p < w * h; ++p)
          if (level.node_of_pixel.ptr<int>()[p] == a) {
            m2 += std::pow(statistic[p] - mean, 2) / m;
            m3 += std::pow(statistic[p] - mean, 3) / m;
          }
        const double vx = xx / m - (x / m) * (x / m), vy = yy / m - (y / m) * (y / m);
        const double cxy = xy / m - (x / m) * (y / m);
        const double l1 = 0.5 * (vx + vy) + std::sqrt(0.25 * (vx - vy) * (vx - vy) + cxy * cxy);
        const double l2 = 0.5 * (vx + vy) - std::sqrt(0.25 * (vx - vy) * (vx - vy) + cxy * cxy);
        const double bw = x1 - x0 + 1, bh = y1 - y0 + 1;
        double context_min = std::numeric_limits<double>::infinity(), context_max = 0;
        for (int k = level.neighbour_offsets[a]; k < level.neighbour_offsets[a + 1]; ++k) {
          const double dist = std::abs(level.statistic[a] - level.statistic[level.neighbours[k]]);
          context_min = std::min(context_min, dist);
          context_max = std::max(context_max, dist);
        }
        if (level.neighbourCount(a) == 0)
          context_min = 0;
        // Left half of the bounding box minus its right half, over every pixel of the box.
        double left = 0, right = 0, n_left = 0, n_right = 0;
        const int xm = (x0 + x1 + 1) / 2;
        for (int v = y0; v <= y1; ++v)
          for (int u = x0; u <= x1; ++u)
            (u < xm ? left : right) += statistic[v * w + u], (u < xm ? n_left : n_right) += 1;
        const double rel_haar = n_right > 0 && n_left > 0 ? left / n_left - right / n_right : 0.0;

        const double expected[] = {mean,
                                   m2,
                                   m3,
                                   x / m / w,
                                   y / m / h,
                                   bh / bw,
                                   (bw * bh - m) / (bw * bh),
                                   l1 / (w * h),
                                   l2 / (w * h),
                                   cxy / (w * h),
                                   m / (w * h),
                                   static_cast<double>(level.neighbourCount(a)),
                                   context_min,
                                   context_max,
                                   bin0 / m,
                                   bin3 / m,
                                   rel_haar};
        for (std::size_t j = 0; j < names.size(); ++j)
          EXPECT_NEAR(values.at<float>(first[a], static_cast<int>(j)), expected[j],
                      1e-3 * (1.0 + std::abs(expected[j])))
              << names[j];
      }
    }
  }
}

TEST(BmaFeatures, GaborHistogramsFindTheStripesOrientation)
{
  // Vertical stripes (intensity varies along u, wavelength 8 px): orientation 0 responds most everywhere.
  cv::Mat stripes(40, 40, CV_8UC1);
  for (int v = 0; v < 40; ++v)
    for (int u = 0; u < 40; ++u)
      stripes.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(128 + 100 * std::cos(2 * 3.14159265 * u / 8.0));
  const BmaFeatures features;
  BmaFrame frame = features.prepare(stripes, cv::Mat(40, 40, CV_32FC1, cv::Scalar(5.0f)));
  const int top = features.options().intensity_aggregation.levels;
  EXPECT_GT(valueOf(features, frame, "int.L" + std::to_string(top) + ".gabor.hist.0", 20, 20), 0.9f);
  EXPECT_GT(valueOf(features, frame, "int.L1.gabor.mean.0", 20, 20),
            5.0f * valueOf(features, frame, "int.L1.gabor.mean.2", 20, 20));
}

TEST(BmaFeatures, TextureFeaturesTellOrientedEdgesFromIsotropicTexture)
{
  BmaFeatures::Options options = BmaFeatures::Options::defaults();
  options.texture = true;
  const BmaFeatures features(options);
  EXPECT_EQ(features.specs().size(), BmaFeatures().specs().size() + 6 * 3 * 4);  // levels × scales × columns
  for (const char* name : {"int.L1.texture.s2.energy", "int.L6.texture.s12.axis", "int.L3.texture.s6.coherence"})
    EXPECT_FALSE(features.specs()[features.idOf(name)].uses_disparity) << name;
  const int size = 64;
  const cv::Mat disparity(size, size, CV_32FC1, cv::Scalar(kNaN));
  // Stripes of wavelength 8 px whose intensity varies along direction (cos a, sin a).
  const auto stripes = [&](double a) {
    cv::Mat image(size, size, CV_8UC1);
    for (int v = 0; v < size; ++v)
      for (int u = 0; u < size; ++u)
        image.at<std::uint8_t>(v, u) =
            static_cast<std::uint8_t>(128 + 100 * std::cos(2 * 3.14159265 * (u * std::cos(a) + v * std::sin(a)) / 8.0));
    return image;
  };
  const auto at = [&](BmaFrame& frame, const std::string& level, const std::string& column) {
    return valueOf(features, frame, "int." + level + ".texture.s6." + column, size / 2, size / 2);
  };
  for (const char* level : {"L1", "L6"}) {
    BmaFrame vertical_edges = features.prepare(stripes(0.0), disparity);
    EXPECT_GT(at(vertical_edges, level, "coherence"), 0.9f) << level;
    EXPECT_GT(at(vertical_edges, level, "vertical"), 0.95f) << level;
    EXPECT_GT(at(vertical_edges, level, "axis"), 0.9f) << level;
    EXPECT_GT(at(vertical_edges, level, "energy"), 20.0f) << level;
    BmaFrame horizontal_edges = features.prepare(stripes(0.5 * 3.14159265), disparity);
    EXPECT_LT(at(horizontal_edges, level, "vertical"), 0.05f) << level;
    EXPECT_GT(at(horizontal_edges, level, "axis"), 0.9f) << level;
    BmaFrame diagonal = features.prepare(stripes(0.25 * 3.14159265), disparity);
    EXPECT_GT(at(diagonal, level, "coherence"), 0.9f) << level;
    EXPECT_NEAR(at(diagonal, level, "vertical"), 0.5f, 0.05f) << level;
    EXPECT_LT(at(diagonal, level, "axis"), -0.8f) << level;
  }
  // Noise has strong gradients in every orientation; a flat image none at all.
  cv::Mat noise(size, size, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  BmaFrame isotropic = features.prepare(noise, disparity);
  EXPECT_GT(at(isotropic, "L1", "energy"), 20.0f);
  EXPECT_LT(at(isotropic, "L1", "coherence"), 0.3f);
  EXPECT_NEAR(at(isotropic, "L1", "vertical"), 0.5f, 0.15f);
  EXPECT_NEAR(at(isotropic, "L1", "axis"), 0.0f, 0.25f);
  // A coarser aggregate's mean quantities are the mass-weighted means of its children's (the levels nest).
  const AggregateHierarchy& h = isotropic.intensityHierarchy();
  for (int l = 1; l < h.levelCount(); ++l) {
    const AggregateLevel& level = h.levels[l];
    const AggregateLevel& finer = h.levels[l - 1];
    const auto value = [&](int lv, const AggregateLevel& agg, int a, const char* column) {
      // The feature at any pixel of aggregate a: find one.
      const int* node = agg.node_of_pixel.ptr<int>();
      int p = 0;
      while (node[p] != a)
        ++p;
      return valueOf(features, isotropic, "int.L" + std::to_string(lv + 1) + ".texture.s2." + column, p % size,
                     p / size);
    };
    for (int a = 0; a < level.size(); a += std::max(1, level.size() / 7))
      for (const char* column : {"energy", "coherence"}) {
        double sum = 0.0;
        for (int c = level.children_offsets[a]; c < level.children_offsets[a + 1]; ++c)
          sum += finer.mass[level.children[c]] * value(l - 1, finer, level.children[c], column);
        const double expected = sum / level.mass[a];
        EXPECT_NEAR(value(l, level, a, column), expected, 1e-5 * std::abs(expected) + 1e-6)
            << "level " << l + 1 << " " << column;
      }
  }
  BmaFrame flat = features.prepare(cv::Mat(size, size, CV_8UC1, cv::Scalar(90)), disparity);
  for (const char* column : {"energy", "coherence", "vertical", "axis"})
    EXPECT_EQ(at(flat, "L1", column), 0.0f) << column;
  // Scales that cannot be computed are refused.
  options.texture_scales_px = {0.1};
  EXPECT_THROW(BmaFeatures{options}, InputError);
  options.texture_scales_px.clear();
  EXPECT_THROW(BmaFeatures{options}, InputError);
}

TEST(BmaFeatures, ColourFeaturesReadLab)
{
  BmaFeatures::Options options = BmaFeatures::Options::defaults();
  options.color = true;
  const BmaFeatures features(options);
  cv::Mat red(10, 10, CV_8UC3, cv::Scalar(30, 30, 220));  // BGR
  BmaFrame frame = features.prepare(red, cv::Mat(10, 10, CV_32FC1, cv::Scalar(kNaN)));
  EXPECT_GT(valueOf(features, frame, "int.L1.lab_a.mean", 4, 4), 160.0f);  // a > 128: red
  EXPECT_FLOAT_EQ(valueOf(features, frame, "int.L1.lab_a.hist.3", 4, 4), 1.0f);
  EXPECT_THROW(features.prepare(cv::Mat(10, 10, CV_8UC1, cv::Scalar(5)), cv::Mat(10, 10, CV_32FC1)), InputError);
}

TEST(BmaFeatures, GeometricFeaturesMeasureHeightTiltAndPlanarity)
{
  // The exact disparity of a classic scene: facades are exact planes standing on the ground 1.2 m below the camera.
  SyntheticSceneGenerator::Options scene_options;
  scene_options.seed = 7;
  const SyntheticScene scene = SyntheticSceneGenerator(scene_options).generate();
  BmaFeatures::Options options = BmaFeatures::Options::defaults();
  options.geometry = true;
  const BmaFeatures features(options);
  GroundPlane ground;
  ground.camera_height_m = scene_options.camera_height_m;
  BmaFrame frame = features.prepare(scene.left, scene.disparity_exact, SceneGeometry{scene.calibration, ground});
  // Every facade pixel: tilt within the scene's ±4° in every window that stays on its facade, a residual of the
  // exact plane near zero; the ground: tilt 90°, height 0.
  int facade_checked = 0, ground_checked = 0;
  const int half = 17 / 2;
  for (int v = half; v < scene.left.rows - half; v += 7)
    for (int u = half; u < scene.left.cols - half; u += 7) {
      const cv::Mat window = scene.facade_ids(cv::Rect(u - half, v - half, 17, 17));
      const std::uint16_t id = scene.facade_ids.at<std::uint16_t>(v, u);
      if (id > 0 && cv::countNonZero(window != id) == 0) {
        ++facade_checked;
        EXPECT_LT(valueOf(features, frame, "pixel.plane_rms.w17", u, v), 1e-3);
        EXPECT_LE(valueOf(features, frame, "pixel.tilt.w17", u, v), 4.5f);
        EXPECT_GE(valueOf(features, frame, "pixel.height", u, v), -0.01f);
      }
      const bool ground_window = cv::countNonZero(scene.building(cv::Rect(u - half, v - half, 17, 17))) == 0 &&
                                 cv::countNonZero(scene.clutter(cv::Rect(u - half, v - half, 17, 17))) == 0 &&
                                 v > scene.calibration.cy_px + 20;
      if (ground_window && std::isfinite(scene.disparity_exact.at<float>(v, u))) {
        ++ground_checked;
        EXPECT_NEAR(valueOf(features, frame, "pixel.height", u, v), 0.0f, 1e-3);
        EXPECT_GT(valueOf(features, frame, "pixel.tilt.w17", u, v), 89.0f);
      }
    }
  EXPECT_GT(facade_checked, 50);
  EXPECT_GT(ground_checked, 50);
  // Aggregates: the share of valid pixels, and undefined values where there are none (the sky is NaN).
  for (int v = 0; v < scene.left.rows; v += 13)
    for (int u = 0; u < scene.left.cols; u += 13) {
      const float share = valueOf(features, frame, "int.L3.valid_share", u, v);
      EXPECT_GE(share, 0.0f);
      EXPECT_LE(share, 1.0f);
      if (share == 0.0f) {
        EXPECT_EQ(valueOf(features, frame, "int.L3.height.mean", u, v), -100.0f);
        EXPECT_EQ(valueOf(features, frame, "int.L3.plane_rms", u, v), -1.0f);
      }
    }
  // Every geometric feature needs the disparity; without a geometry prepare() refuses a frame with disparity.
  for (const char* name : {"pixel.height", "int.L1.tilt", "int.L6.height.max", "pixel.tilt.w9"})
    EXPECT_TRUE(features.specs()[features.idOf(name)].uses_disparity) << name;
  EXPECT_THROW(features.prepare(scene.left, scene.disparity_exact), InputError);
  const cv::Mat none(scene.left.size(), CV_32FC1, cv::Scalar(kNaN));
  EXPECT_NO_THROW(features.prepare(scene.left, none));  // no valid disparity: nothing to measure
}

TEST(BmaFeatures, RowsAndPixelListsGiveTheSameValues)
{
  SyntheticSceneGenerator::Options scene_options;
  scene_options.width = 64;
  scene_options.height = 40;
  const SyntheticScene scene = SyntheticSceneGenerator(scene_options).generate();
  const BmaFeatures features;
  BmaFrame frame = features.prepare(scene.left, scene.disparity);
  std::vector<int> ids(features.specs().size());
  std::iota(ids.begin(), ids.end(), 0);
  cv::Mat rows, listed;
  features.computeRows(frame, ids, 10, 13, rows);
  std::vector<int> pixels;
  for (int p = 10 * 64; p < 13 * 64; ++p)
    pixels.push_back(p);
  features.compute(frame, ids, pixels, listed);
  ASSERT_EQ(rows.size(), listed.size());
  EXPECT_EQ(cv::norm(rows, listed, cv::NORM_INF), 0.0);
  EXPECT_TRUE(cv::checkRange(rows));
}

TEST(BmaFeatures, RejectsBadInput)
{
  const BmaFeatures features;
  const cv::Mat gray(8, 8, CV_8UC1, cv::Scalar(3));
  const cv::Mat disparity(8, 8, CV_32FC1, cv::Scalar(2.0f));
  EXPECT_THROW(features.prepare(cv::Mat(), disparity), InputError);
  EXPECT_THROW(features.prepare(gray, cv::Mat(8, 9, CV_32FC1)), InputError);
  EXPECT_THROW(features.prepare(gray, cv::Mat(8, 8, CV_16UC1)), InputError);
  EXPECT_THROW(features.prepare(cv::Mat(8, 8, CV_16UC1), disparity), InputError);
  BmaFrame frame = features.prepare(gray, disparity);
  cv::Mat out;
  EXPECT_THROW(features.compute(frame, {-1}, {0}, out), InputError);
  EXPECT_THROW(features.compute(frame, {static_cast<int>(features.specs().size())}, {0}, out), InputError);
  EXPECT_THROW(features.compute(frame, {0}, {64}, out), InputError);
  EXPECT_THROW(features.computeRows(frame, {0}, 4, 9, out), InputError);
  const BmaFeatures other;
  EXPECT_THROW(other.compute(frame, {0}, {0}, out), InputError);

  BmaFeatures::Options options = BmaFeatures::Options::defaults();
  options.patch_sides_px.clear();
  EXPECT_THROW(BmaFeatures{options}, InputError);
  options = BmaFeatures::Options::defaults();
  options.disparity_aggregation.levels = options.intensity_aggregation.levels + 1;
  EXPECT_THROW(BmaFeatures{options}, InputError);
  options = BmaFeatures::Options::defaults();
  options.gradient_sigma_px = 0.0;
  EXPECT_THROW(BmaFeatures{options}, InputError);
}

}  // namespace
}  // namespace facade
