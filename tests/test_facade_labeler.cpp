#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/facade_labeler.h"

namespace {

using facade::FacadeLabeler;

/// Eq. 18 evaluated directly, x_s = ±1 from the mask.
double isingEnergy(const cv::Mat& probability, const cv::Mat& mask, double gamma)
{
  double e = 0.0;
  const auto x = [&](int u, int v) { return mask.at<std::uint8_t>(v, u) ? 1.0 : -1.0; };
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const double p = probability.at<float>(v, u);
      const double b = mask.at<std::uint8_t>(v, u) ? 1.0 : 0.0;
      e += (1.0 - b) * p + b * (1.0 - p);
      if (u + 1 < mask.cols)
        e -= gamma * x(u, v) * x(u + 1, v);
      if (v + 1 < mask.rows)
        e -= gamma * x(u, v) * x(u, v + 1);
    }
  return e;
}

TEST(FacadeLabeler, MidLevelIsTheExactIsingOptimumOnATinyGrid)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (const double gamma : {0.05, 0.2, 1.0}) {
    cv::Mat probability(3, 4, CV_32FC1);
    for (auto it = probability.begin<float>(); it != probability.end<float>(); ++it)
      *it = uniform(rng);
    FacadeLabeler::Options options = FacadeLabeler::Options::paper();
    options.gamma_mid = gamma;
    const auto result = FacadeLabeler(options).labelBuilding(probability);
    double best = std::numeric_limits<double>::infinity();
    for (int bits = 0; bits < (1 << 12); ++bits) {
      cv::Mat mask(3, 4, CV_8UC1);
      for (int s = 0; s < 12; ++s)
        mask.at<std::uint8_t>(s / 4, s % 4) = (bits >> s) & 1 ? 255 : 0;
      best = std::min(best, isingEnergy(probability, mask, gamma));
    }
    EXPECT_NEAR(result.energy, best, 1e-6) << "gamma " << gamma;
    EXPECT_NEAR(isingEnergy(probability, result.mask, gamma), best, 1e-6) << "gamma " << gamma;
  }
}

TEST(FacadeLabeler, RelabellingSomePixelsIsTheExactOptimumWithTheRestFixed)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (const double gamma : {0.05, 0.3, 1.0}) {
    cv::Mat probability(3, 4, CV_32FC1);
    for (auto it = probability.begin<float>(); it != probability.end<float>(); ++it)
      *it = uniform(rng);
    cv::Mat fixed(3, 4, CV_8UC1);
    for (int s = 0; s < 12; ++s)
      fixed.at<std::uint8_t>(s / 4, s % 4) = uniform(rng) < 0.5f ? 255 : 0;
    cv::Mat active(3, 4, CV_8UC1, cv::Scalar(0));
    const int free_sites[] = {1, 2, 5, 6, 7, 10};
    for (const int s : free_sites)
      active.at<std::uint8_t>(s / 4, s % 4) = 255;
    FacadeLabeler::Options options = FacadeLabeler::Options::paper();
    options.gamma_mid = gamma;
    const auto result = FacadeLabeler(options).relabelBuilding(probability, fixed, active);
    double best = std::numeric_limits<double>::infinity();
    for (int bits = 0; bits < (1 << 6); ++bits) {
      cv::Mat mask = fixed.clone();
      for (int k = 0; k < 6; ++k)
        mask.at<std::uint8_t>(free_sites[k] / 4, free_sites[k] % 4) = (bits >> k) & 1 ? 255 : 0;
      best = std::min(best, isingEnergy(probability, mask, gamma));
    }
    EXPECT_EQ(cv::countNonZero((result.mask != fixed) & (active == 0)), 0) << "gamma " << gamma;
    EXPECT_NEAR(isingEnergy(probability, result.mask, gamma), best, 1e-6) << "gamma " << gamma;
    EXPECT_NEAR(result.energy, best, 1e-6) << "gamma " << gamma;
  }
  FacadeLabeler labeler;
  const cv::Mat p(3, 4, CV_32FC1, cv::Scalar(0.5f));
  EXPECT_THROW(labeler.relabelBuilding(p, cv::Mat(3, 3, CV_8UC1, cv::Scalar(0)), cv::Mat(3, 4, CV_8UC1)),
               facade::InputError);
}

TEST(FacadeLabeler, MidLevelSmoothsPixelNoise)
{
  // A building rectangle under independent noise: the cut recovers it far better than thresholding.
  std::mt19937 rng(9);
  std::normal_distribution<float> noise(0.0f, 0.3f);
  cv::Mat truth(60, 80, CV_8UC1, cv::Scalar(0));
  truth(cv::Rect(20, 10, 40, 40)).setTo(255);
  cv::Mat probability(truth.size(), CV_32FC1);
  for (int v = 0; v < truth.rows; ++v)
    for (int u = 0; u < truth.cols; ++u)
      probability.at<float>(v, u) = std::clamp((truth.at<std::uint8_t>(v, u) ? 0.7f : 0.3f) + noise(rng), 0.0f, 1.0f);
  FacadeLabeler::Options options = FacadeLabeler::Options::defaults();
  const auto result = FacadeLabeler(options).labelBuilding(probability);
  const int wrong = cv::countNonZero(result.mask != truth);
  const int wrong_threshold = cv::countNonZero((probability > 0.5f) != truth);
  EXPECT_LT(wrong, wrong_threshold / 5) << wrong << " vs " << wrong_threshold;
}

TEST(FacadeLabeler, RejectsBadProbabilityMaps)
{
  FacadeLabeler labeler;
  EXPECT_THROW(labeler.labelBuilding(cv::Mat()), facade::InputError);
  EXPECT_THROW(labeler.labelBuilding(cv::Mat(4, 4, CV_8UC1, cv::Scalar(100))), facade::InputError);
  cv::Mat p(4, 4, CV_32FC1, cv::Scalar(0.5));
  p.at<float>(1, 2) = 1.5f;
  EXPECT_THROW(labeler.labelBuilding(p), facade::InputError);
  p.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(labeler.labelBuilding(p), facade::InputError);
}

/// Two planes meeting at column 50 of an 80×50 frame, with disparity noise.
/// defaults() with every hole filled by its border's label and the per-region MRF (enclosed_holes_only off), the
/// data term normalised by D_max and γ_h = 0.05 whatever the width: the fill of invalid regions as a mechanism.
FacadeLabeler::Options regionFillOptions()
{
  FacadeLabeler::Options options = FacadeLabeler::Options::defaults();
  options.enclosed_holes_only = false;
  options.plane_residual_scale_px = 0.0;
  options.smoothness_reference_width_px = 0;
  options.gamma_high = 0.05;
  return options;
}

struct TwoPlanes
{
  facade::Plane left{0.02, 0.01, 20.0};
  facade::Plane right{-0.06, 0.01, 24.0};  // equal to `left` at u = 50
  cv::Mat disparity;
  TwoPlanes() : disparity(50, 80, CV_32FC1)
  {
    std::mt19937 rng(2);
    std::normal_distribution<float> noise(0.0f, 0.1f);
    for (int v = 0; v < disparity.rows; ++v)
      for (int u = 0; u < disparity.cols; ++u)
        disparity.at<float>(v, u) = static_cast<float>((u < 50 ? left : right).disparityAt(u, v)) + noise(rng);
  }
};

TEST(FacadeLabeler, HighLevelAssignsEachFacadeItsPlane)
{
  const TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  for (const auto& options : {FacadeLabeler::Options::paper(), FacadeLabeler::Options::defaults()}) {
    FacadeLabeler::Options o = options;
    o.gamma_high = std::min(o.gamma_high, 0.05);  // the frame is small: 1 per edge would merge the two facades
    const auto result = FacadeLabeler(o).labelFacades(scene.disparity, building, {scene.left, scene.right});
    int right_label = 0;
    for (int v = 0; v < scene.disparity.rows; ++v)
      for (int u = 0; u < scene.disparity.cols; ++u) {
        const int expected = u < 50 ? 1 : 2;
        right_label += result.labels.at<std::uint16_t>(v, u) == expected;
      }
    EXPECT_GT(right_label, 0.97 * scene.disparity.total());
    ASSERT_EQ(result.pixels.size(), 2u);
    EXPECT_EQ(result.pixels[0] + result.pixels[1], cv::countNonZero(result.labels));
    // Each label's fit holds exactly its pixels within the refit band of its returned plane.
    ASSERT_EQ(result.fits.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      facade::PlaneFit expected;
      for (int v = 0; v < scene.disparity.rows; ++v)
        for (int u = 0; u < scene.disparity.cols; ++u) {
          const float d = scene.disparity.at<float>(v, u);
          if (result.labels.at<std::uint16_t>(v, u) == k + 1 &&
              result.planes[k].residualPx(u, v, d) < o.refit_inlier_px)
            expected.add(u, v, d);
        }
      EXPECT_GT(expected.count(), 0u);
      EXPECT_EQ(result.fits[k].count(), expected.count());
      facade::Plane got_plane, expected_plane;
      ASSERT_TRUE(result.fits[k].solve(got_plane));
      ASSERT_TRUE(expected.solve(expected_plane));
      EXPECT_EQ(got_plane.coefficients(), expected_plane.coefficients());
      EXPECT_EQ(result.fits[k].residualSumOfSquares(), expected.residualSumOfSquares());
    }
  }
}

TEST(FacadeLabeler, RefitMovesAPlaneOntoItsPixels)
{
  const TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  FacadeLabeler::Options o = FacadeLabeler::Options::defaults();
  const facade::Plane off(scene.left.a(), scene.left.b(), scene.left.c() + 0.3);  // 0.3 px too near everywhere
  const auto result = FacadeLabeler(o).labelFacades(scene.disparity, building, {off, scene.right});
  EXPECT_GE(result.labellings, 1);
  for (const auto& [u, v] : {std::pair<int, int>{0, 0}, {49, 49}, {20, 25}})
    EXPECT_NEAR(result.planes[0].disparityAt(u, v), scene.left.disparityAt(u, v), 0.03);
  // Without a refit the planes are those given.
  o.refit_iterations = 0;
  const auto plain = FacadeLabeler(o).labelFacades(scene.disparity, building, {off, scene.right});
  EXPECT_EQ(plain.planes[0].coefficients(), off.coefficients());
}

TEST(FacadeLabeler, AReusedLabelerGivesWhatNewOnesGive)
{
  // A labeler keeps its MRFs' buffers between calls: frames of two sizes, in turn, must come out as they do from a
  // new labeler, and so must a copy's (which has buffers of its own) and those of a labeler another was assigned
  // to (its options, its own used buffers).
  const TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  cv::Mat small_disparity = scene.disparity(cv::Rect(20, 10, 60, 30)).clone();
  cv::Mat small_building = building(cv::Rect(20, 10, 60, 30)).clone();
  small_building(cv::Rect(0, 0, 10, 10)).setTo(0);
  cv::Mat probability(scene.disparity.size(), CV_32FC1);
  cv::randu(probability, 0.0, 1.0);
  const std::vector<facade::Plane> planes = {scene.left, scene.right};
  FacadeLabeler reused(FacadeLabeler::Options::defaults());
  FacadeLabeler copy = reused;
  FacadeLabeler assigned(FacadeLabeler::Options::paper());
  for (int round = 0; round < 3; ++round) {
    if (round == 2)
      assigned = reused;  // the options of the one, the used buffers of the other
    for (const auto& [disparity, mask] : {std::pair{scene.disparity, building}, {small_disparity, small_building}}) {
      const auto expected = FacadeLabeler(FacadeLabeler::Options::defaults()).labelFacades(disparity, mask, planes);
      FacadeLabeler& labeler = round == 0 ? reused : round == 1 ? copy : assigned;
      if (round == 0)  // the paper's labelling, so that the buffers assigned over hold another labelling's state
        assigned.labelFacades(disparity, mask, planes);
      const auto got = labeler.labelFacades(disparity, mask, planes);
      EXPECT_EQ(cv::countNonZero(got.labels != expected.labels), 0);
      EXPECT_EQ(got.energy, expected.energy);
      EXPECT_EQ(got.pixels, expected.pixels);
    }
    const auto expected = FacadeLabeler(FacadeLabeler::Options::defaults()).labelBuilding(probability);
    const auto got = reused.labelBuilding(probability);
    EXPECT_EQ(cv::countNonZero(got.mask != expected.mask), 0);
    EXPECT_EQ(got.energy, expected.energy);
  }
}

TEST(FacadeLabeler, DroppingUnusedPlanesAndEarlyRefitsKeepTheLabelsConverged)
{
  // A third candidate no pixel wants: the labelling after the refit offers only the two planes used, the first
  // labelling runs one cycle, and the result is still a converged labelling whose planes fit its labels.
  const TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  const facade::Plane stray(0.0, 0.0, 200.0);
  FacadeLabeler::Options o = FacadeLabeler::Options::defaults();
  ASSERT_TRUE(o.drop_unused_planes);
  ASSERT_EQ(o.cycles_before_refit, 1);
  const auto result = FacadeLabeler(o).labelFacades(scene.disparity, building, {scene.left, stray, scene.right});
  ASSERT_EQ(result.planes.size(), 3u);
  EXPECT_EQ(result.pixels[1], 0);
  EXPECT_EQ(result.planes[1].coefficients(), stray.coefficients());  // dropped, not refitted
  EXPECT_TRUE(result.summary.converged);
  EXPECT_EQ(result.labellings, 2);
  // Offering every plane and converging each labelling finds the same labels here.
  o.drop_unused_planes = false;
  o.cycles_before_refit = 0;
  const auto full = FacadeLabeler(o).labelFacades(scene.disparity, building, {scene.left, stray, scene.right});
  EXPECT_EQ(cv::countNonZero(full.labels != result.labels), 0);
  EXPECT_EQ(full.pixels, result.pixels);
}

TEST(FacadeLabeler, BackgroundStaysLabelZeroUnderDefault)
{
  const TwoPlanes scene;
  cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  building(cv::Rect(10, 10, 15, 20)).setTo(0);  // a tree in front of the left facade
  const auto result = FacadeLabeler(FacadeLabeler::Options::defaults())
                          .labelFacades(scene.disparity, building, {scene.left, scene.right});
  EXPECT_EQ(cv::countNonZero(result.labels(cv::Rect(10, 10, 15, 20))), 0);
}

TEST(FacadeLabeler, InvalidRegionsTakeTheirBordersLabelWithTheRegionFill)
{
  // Three regions of building pixels without a disparity: a hole inside the left facade (its label, as the MRF
  // gives it), a band across the border between the facades (cut where they meet), a strip between two trees
  // (the background's label 0) and a blob cut off from every pixel with a disparity by background (label 0).
  TwoPlanes scene;
  cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scene.disparity(cv::Rect(10, 10, 12, 10)).setTo(nan);  // hole in the left facade
  scene.disparity(cv::Rect(42, 30, 20, 6)).setTo(nan);   // across u = 50: 8 columns left of it, 12 right
  building(cv::Rect(20, 35, 6, 15)).setTo(0);            // two trees, and between them
  building(cv::Rect(28, 35, 6, 15)).setTo(0);
  scene.disparity(cv::Rect(26, 35, 2, 15)).setTo(nan);  // a strip of the facade they occlude
  building(cv::Rect(62, 0, 18, 8)).setTo(0);            // background around a blob
  building(cv::Rect(68, 2, 6, 4)).setTo(255);
  scene.disparity(cv::Rect(62, 0, 18, 8)).setTo(nan);
  FacadeLabeler::Options options = regionFillOptions();
  ASSERT_TRUE(options.fill_invalid_regions);
  const auto filled = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});
  options.fill_invalid_regions = false;
  const auto in_mrf = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});

  const auto label = [&](const cv::Mat& labels, int u, int v) { return labels.at<std::uint16_t>(v, u); };
  for (int v = 10; v < 20; ++v)
    for (int u = 10; u < 22; ++u) {
      EXPECT_EQ(label(filled.labels, u, v), 1) << u << ", " << v;
      EXPECT_EQ(label(in_mrf.labels, u, v), 1) << u << ", " << v;
    }
  // The band: its border is mostly label 2's (2·12 + 6 edges against 2·8 + 6), so it starts as label 2; the MRF
  // over the regions then cuts it where the facades meet, as the MRF over the whole frame does.
  // (Columns 49-51 tie: the whole-frame MRF cut the rows at 50 | 51, the regions' MRF at 49 | 50.)
  for (int v = 30; v < 36; ++v)
    for (int u = 42; u < 62; ++u) {
      if (u < 49 || u > 51) {
        EXPECT_EQ(label(filled.labels, u, v), u < 50 ? 1 : 2) << u << ", " << v;
        EXPECT_EQ(label(filled.labels, u, v), label(in_mrf.labels, u, v)) << u << ", " << v;
      }
    }
  EXPECT_EQ(cv::countNonZero(filled.labels(cv::Rect(62, 0, 18, 8))), 0);
  // The strip borders the trees over 30 edges and the facade over 2: label 0, the background's.
  EXPECT_EQ(cv::countNonZero(filled.labels(cv::Rect(20, 35, 14, 15))), 0);
  EXPECT_EQ(cv::countNonZero(in_mrf.labels(cv::Rect(20, 35, 14, 15))), 0);
  // The counts and the energy include the filled pixels.
  EXPECT_EQ(filled.pixels[0] + filled.pixels[1], cv::countNonZero(filled.labels));
  EXPECT_NEAR(filled.energy, in_mrf.energy, 2.0 * options.gamma_high);  // a step in the cut, at most
}

TEST(FacadeLabeler, OnlyHolesInsideAFacadeInheritItsLabel)
{
  // Four regions of building pixels without a disparity: a hole inside the left facade (inherits label 1), a band
  // on the frame's left border (the matcher's unmatched columns: no label), a patch between the facades (its border
  // is half label 1, half label 2: no label) and a strip under the top border (the sky above a roof: no label).
  TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  scene.disparity(cv::Rect(10, 12, 12, 10)).setTo(nan);  // hole in the left facade
  scene.disparity(cv::Rect(0, 20, 5, 20)).setTo(nan);    // left border band
  scene.disparity(cv::Rect(44, 30, 12, 8)).setTo(nan);   // across u = 50
  scene.disparity(cv::Rect(55, 0, 20, 3)).setTo(nan);    // along the top border
  FacadeLabeler::Options options = FacadeLabeler::Options::defaults();
  options.enclosed_holes_only = true;
  const auto result = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});
  const auto labelled = [&](const cv::Rect& r) { return cv::countNonZero(result.labels(r)); };
  EXPECT_EQ(labelled(cv::Rect(10, 12, 12, 10)), 120);
  EXPECT_EQ(cv::countNonZero(result.labels(cv::Rect(10, 12, 12, 10)) == 1), 120);
  EXPECT_EQ(labelled(cv::Rect(0, 20, 5, 20)), 0);
  EXPECT_EQ(labelled(cv::Rect(44, 30, 12, 8)), 0);
  EXPECT_EQ(labelled(cv::Rect(55, 0, 20, 3)), 0);
  // The pixels with a disparity keep the labels the MRF gave them.
  options.enclosed_holes_only = false;
  const auto filled_all = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});
  EXPECT_EQ(cv::countNonZero((result.labels != filled_all.labels) & (scene.disparity == scene.disparity)), 0);
  EXPECT_GT(cv::countNonZero(filled_all.labels(cv::Rect(0, 20, 5, 20))), 0);  // the old fill labels the band
  EXPECT_EQ(result.pixels[0] + result.pixels[1], cv::countNonZero(result.labels));
  // The patch across u = 50 borders label 1 over 20 of its 40 edges and label 2 over the other 20: with
  // hole_border_share 0.5 one label's half suffices and it inherits (label 1: the lower of a tie).
  options.enclosed_holes_only = true;
  options.hole_border_share = 0.5;
  const auto lenient = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});
  EXPECT_EQ(cv::countNonZero(lenient.labels(cv::Rect(44, 30, 12, 8))), 96);
  EXPECT_EQ(cv::countNonZero(lenient.labels(cv::Rect(0, 20, 5, 20))), 0);  // the border band still gets none
}

TEST(FacadeLabeler, ResidualScaleLeavesPixelsNoPlaneExplainsUnlabelled)
{
  // A blob of the left facade 4 px in front of it (a tree crown, a sign): with D_max (paper) any plane is cheaper
  // than no plane on a building pixel; with a 1 px residual scale the blob gets no plane.
  TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  scene.disparity(cv::Rect(15, 15, 12, 12)) += 4.0f;
  FacadeLabeler::Options options = FacadeLabeler::Options::defaults();
  options.refit_iterations = 0;
  options.plane_residual_scale_px = 0.0;  // D_max
  const auto d_max = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});
  options.plane_residual_scale_px = 1.0;
  const auto scaled = FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left, scene.right});
  EXPECT_EQ(cv::countNonZero(d_max.labels(cv::Rect(15, 15, 12, 12))), 144);
  EXPECT_LT(cv::countNonZero(scaled.labels(cv::Rect(17, 17, 8, 8))), 4);  // the blob's inside: no plane
  // Pixels on the planes keep them.
  EXPECT_GT(cv::countNonZero(scaled.labels), 0.95 * (scene.disparity.total() - 144));
  options.plane_residual_scale_px = -1.0;
  EXPECT_THROW(FacadeLabeler(options).labelFacades(scene.disparity, building, {scene.left}), facade::InputError);
}

/// γ·[l_s ≠ l_t] over the frame's edges with at least one end in \p region: what the labels of a region without a
/// disparity cost, every other pixel fixed (every label's data cost is the same there).
double regionPotts(const cv::Mat& labels, const cv::Rect& region, double gamma)
{
  double e = 0.0;
  const cv::Rect frame(0, 0, labels.cols, labels.rows);
  for (int v = region.y; v < region.y + region.height; ++v)
    for (int u = region.x; u < region.x + region.width; ++u)
      for (const cv::Point t : {cv::Point(u + 1, v), cv::Point(u, v + 1), cv::Point(u - 1, v), cv::Point(u, v - 1)}) {
        const bool inside_edge = region.contains(t);
        // An edge inside the region once (from its left or top end), one to a fixed pixel from the region's end.
        if (frame.contains(t) && (!inside_edge || t.x > u || t.y > v))
          e += gamma * (labels.at<std::uint16_t>(v, u) != labels.at<std::uint16_t>(t));
      }
  return e;
}

TEST(FacadeLabeler, EachInvalidRegionIsLabelledByItsOwnMrf)
{
  // Small regions without a disparity, each alone with every other pixel fixed. Two border labels take one cut,
  // which must be the optimum over every labelling of the region with any label (3^n, enumerated); three take
  // alpha-expansion, where no expansion move (2^n per label, enumerated) may lower the cost.
  struct Case
  {
    cv::Rect region, tree;  // tree: background pixels (empty: none)
    int border_labels;
  };
  // The MRF cuts the rows between u = 50 and 51 (the planes meet at u = 50). Each strip across that cut borders
  // label 1 more than label 2, so it starts as label 1: the cut must then be found by the region's MRF.
  const std::vector<Case> cases = {
      {{46, 20, 8, 1}, {}, 2},              // one row across the cut: 7 edges to label 2 against 1 through it
      {{48, 25, 4, 3}, {}, 2},              // three rows: 5 edges to label 2 against 3
      {{46, 20, 8, 1}, {44, 15, 5, 5}, 3},  // under a tree's corner: labels 0, 1, 2; label 1 starts, 2 must expand
      {{0, 0, 3, 3}, {3, 0, 2, 2}, 2},      // in the frame's corner: no cost on the frame's edge
      {{30, 45, 3, 4}, {27, 44, 3, 6}, 2},  // at the bottom edge beside a tree
  };

  TwoPlanes scene;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const Case& c : cases) {
    cv::Mat disparity = scene.disparity.clone();
    cv::Mat building(disparity.size(), CV_8UC1, cv::Scalar(255));
    if (!c.tree.empty()) {
      building(c.tree).setTo(0);
      disparity(c.tree).setTo(nan);
    }
    disparity(c.region).setTo(nan);
    const FacadeLabeler::Options options = regionFillOptions();
    const double gamma = options.gamma_high;
    const auto result = FacadeLabeler(options).labelFacades(disparity, building, {scene.left, scene.right});
    const double got = regionPotts(result.labels, c.region, gamma);
    std::vector<cv::Point> pixels;
    for (int v = c.region.y; v < c.region.y + c.region.height; ++v)
      for (int u = c.region.x; u < c.region.x + c.region.width; ++u)
        pixels.emplace_back(u, v);
    const int n = static_cast<int>(pixels.size());
    cv::Mat trial = result.labels.clone();
    if (c.border_labels == 2) {
      double best = std::numeric_limits<double>::infinity();
      int count = 1;
      for (int i = 0; i < n; ++i)
        count *= 3;
      for (int code = 0; code < count; ++code) {
        for (int i = 0, rest = code; i < n; ++i, rest /= 3)
          trial.at<std::uint16_t>(pixels[static_cast<std::size_t>(i)]) = static_cast<std::uint16_t>(rest % 3);
        best = std::min(best, regionPotts(trial, c.region, gamma));
      }
      EXPECT_NEAR(got, best, 1e-9) << c.region;
    } else {
      for (int alpha = 0; alpha < 3; ++alpha)
        for (int subset = 1; subset < (1 << n); ++subset) {
          result.labels.copyTo(trial);
          for (int i = 0; i < n; ++i)
            if (subset & (1 << i))
              trial.at<std::uint16_t>(pixels[static_cast<std::size_t>(i)]) = static_cast<std::uint16_t>(alpha);
          EXPECT_GE(regionPotts(trial, c.region, gamma), got - 1e-9) << c.region << " alpha " << alpha;
        }
    }
  }
}

TEST(FacadeLabeler, HighLevelEnergyIsEquation20)
{
  // 2×2 frame, one plane; D_max = max disparity = 10 under paper.
  cv::Mat disparity = (cv::Mat_<float>(2, 2) << 10.0f, 9.0f, std::numeric_limits<float>::quiet_NaN(), 8.0f);
  cv::Mat building = (cv::Mat_<std::uint8_t>(2, 2) << 255, 255, 255, 0);
  const facade::Plane plane(0.0, 0.0, 9.0);
  FacadeLabeler::Options o = FacadeLabeler::Options::paper();
  o.gamma_high = 0.25;
  const auto result = FacadeLabeler(o).labelFacades(disparity, building, {plane});
  double expected = 0.0;
  const double costs[2][2][2] = {// [v][u][label]
                                 {{std::exp(1.0), std::exp(0.1)}, {std::exp(1.0), std::exp(0.0)}},
                                 {{1.0, 1.0}, {1.0, std::exp(0.1)}}};
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 2; ++u)
      expected += costs[v][u][result.labels.at<std::uint16_t>(v, u)];
  const auto l = [&](int u, int v) { return result.labels.at<std::uint16_t>(v, u); };
  expected +=
      o.gamma_high * ((l(0, 0) != l(1, 0)) + (l(0, 1) != l(1, 1)) + (l(0, 0) != l(0, 1)) + (l(1, 0) != l(1, 1)));
  EXPECT_NEAR(result.energy, expected, 1e-6);
  // And it is the optimum of the 2^4 labellings.
  double best = std::numeric_limits<double>::infinity();
  for (int bits = 0; bits < 16; ++bits) {
    double e = 0.0;
    const auto b = [&](int u, int v) { return (bits >> (2 * v + u)) & 1; };
    for (int v = 0; v < 2; ++v)
      for (int u = 0; u < 2; ++u)
        e += costs[v][u][b(u, v)];
    e += o.gamma_high * ((b(0, 0) != b(1, 0)) + (b(0, 1) != b(1, 1)) + (b(0, 0) != b(0, 1)) + (b(1, 0) != b(1, 1)));
    best = std::min(best, e);
  }
  EXPECT_NEAR(result.energy, best, 1e-6);
}

TEST(FacadeLabeler, DegenerateInputsGiveValidResults)
{
  const TwoPlanes scene;
  const cv::Mat building(scene.disparity.size(), CV_8UC1, cv::Scalar(255));
  FacadeLabeler labeler(FacadeLabeler::Options::defaults());
  const auto none = labeler.labelFacades(scene.disparity, building, {});
  EXPECT_EQ(cv::countNonZero(none.labels), 0);
  EXPECT_TRUE(none.pixels.empty());
  const cv::Mat invalid(scene.disparity.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const auto blind = labeler.labelFacades(invalid, building, {scene.left});
  EXPECT_EQ(blind.labels.size(), scene.disparity.size());
  const auto nothing = labeler.labelFacades(scene.disparity, cv::Mat(scene.disparity.size(), CV_8UC1, cv::Scalar(0)),
                                            {scene.left, scene.right});
  EXPECT_EQ(cv::countNonZero(nothing.labels), 0);
  EXPECT_THROW(labeler.labelFacades(scene.disparity, cv::Mat(3, 3, CV_8UC1), {scene.left}), facade::InputError);
  EXPECT_THROW(labeler.labelFacades(cv::Mat(), building, {scene.left}), facade::InputError);
  EXPECT_THROW(labeler.labelFacades(scene.disparity, building, {facade::Plane(NAN, 0, 0)}), facade::InputError);
}

TEST(FacadeLabeler, OptionsAreValidated)
{
  FacadeLabeler::Options o;
  o.gamma_high = -1.0;
  EXPECT_THROW(o.validate(), facade::InputError);
  o = FacadeLabeler::Options();
  o.max_disparity_quantile = 0.0;
  EXPECT_THROW(o.validate(), facade::InputError);
  o = FacadeLabeler::Options();
  o.max_cycles = 0;
  EXPECT_THROW(o.validate(), facade::InputError);
  o = FacadeLabeler::Options();
  o.cycles_before_refit = -1;
  EXPECT_THROW(o.validate(), facade::InputError);
  o = FacadeLabeler::Options();
  o.fill_invalid_regions = true;  // needs the background fixed at label 0
  EXPECT_THROW(o.validate(), facade::InputError);
  EXPECT_NO_THROW(FacadeLabeler::Options::defaults().validate());
}

}  // namespace
