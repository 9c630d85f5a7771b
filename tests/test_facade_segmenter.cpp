#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "facade/errors.h"
#include "facade/facade_segmenter.h"
#include "facade/synthetic_scene.h"

namespace {

using facade::FacadeSegmenter;

const facade::SyntheticScene& scene()
{
  static const facade::SyntheticScene s = [] {
    facade::SyntheticSceneGenerator::Options o;
    o.seed = 24;  // the sample frame in data/
    return facade::SyntheticSceneGenerator(o).generate();
  }();
  return s;
}

TEST(FacadeSegmenter, ResultIsConsistent)
{
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  for (const auto* preset : {"paper", "default", "default{grow_facades=1}", "default{lattice_step=2}",
                             "paper{lattice_step=3}"}) {
    const auto result = FacadeSegmenter(FacadeSegmenter::Options::fromSpec(preset, 16.0))
                            .segment(scene().disparity, probability, scene().calibration);
    ASSERT_EQ(result.building.size(), scene().disparity.size());
    if (std::string(preset) != "paper") {  // planes only on the building, which holds what the facades grew onto
      EXPECT_EQ(cv::countNonZero((result.facades != 0) & (result.building == 0)), 0) << preset;
    }
    ASSERT_EQ(result.facades.type(), CV_16UC1);
    ASSERT_FALSE(result.planes.empty()) << preset;
    std::size_t labelled = 0;
    for (std::size_t i = 0; i < result.planes.size(); ++i) {
      const auto& f = result.planes[i];
      EXPECT_EQ(f.id, static_cast<int>(i) + 1);
      EXPECT_FALSE(f.indices.indices.empty());
      EXPECT_TRUE(std::is_sorted(f.indices.indices.begin(), f.indices.indices.end()));
      for (const auto index : f.indices.indices)
        ASSERT_EQ(result.facades.ptr<std::uint16_t>()[index], f.id);
      labelled += f.indices.indices.size();
      // The fit of its band inliers measured both or neither (too few inliers, or all on one line).
      EXPECT_EQ(f.hasCovariance(), std::isfinite(f.residual_rms_px)) << preset << " facade " << f.id;
      if (f.inliers >= 100) {
        EXPECT_TRUE(f.hasCovariance()) << preset << " facade " << f.id << ", " << f.inliers << " inliers";
      }
      EXPECT_LE(f.inliers, f.indices.indices.size());
      EXPECT_GE(f.candidate_id, 1);
    }
    EXPECT_EQ(labelled, static_cast<std::size_t>(cv::countNonZero(result.facades)));
    ASSERT_FALSE(result.timing_ms.empty());
    EXPECT_EQ(result.timing_ms.back().first, "total");
  }
}

TEST(FacadeSegmenter, DefaultKeepsPlanesOnTheBuilding)
{
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  const auto result = FacadeSegmenter(FacadeSegmenter::Options::defaults(16.0))
                          .segment(scene().disparity, probability, scene().calibration);
  EXPECT_EQ(cv::countNonZero((result.facades > 0) & (result.building == 0)), 0);
}

TEST(FacadeSegmenter, DegenerateFramesGiveNoFacades)
{
  FacadeSegmenter segmenter(FacadeSegmenter::Options::defaults(16.0));
  const cv::Mat background(scene().disparity.size(), CV_32FC1, cv::Scalar(0.0));
  const auto none = segmenter.segment(scene().disparity, background, scene().calibration);
  EXPECT_EQ(cv::countNonZero(none.building), 0);
  EXPECT_TRUE(none.planes.empty());
  EXPECT_EQ(cv::countNonZero(none.facades), 0);
  const cv::Mat invalid(scene().disparity.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const auto blind =
      segmenter.segment(invalid, facade::noisyBuildingProbability(scene().building), scene().calibration);
  EXPECT_TRUE(blind.candidates.planes.empty());
  EXPECT_TRUE(blind.planes.empty());
}

/// The fit of a disparity plane's pixels in [u0, u1) × [v0, v1), with Gaussian noise.
facade::PlaneFit noisyFit(const facade::Plane& plane, int u0, int u1, int v0, int v1, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.2);
  facade::PlaneFit fit;
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u)
      fit.add(u, v, plane.disparityAt(u, v) + noise(rng));
  return fit;
}

TEST(GroupCoplanarFacades, MergesThePiecesOfOnePlaneOnly)
{
  const facade::StereoCalibration calibration{412.6, 0.14, 255.9, 155.8};
  // A wall 8 m away yawed 30°, seen in three pieces (a tree trunk and a pole in front of it); a parallel wall 1 px of
  // disparity behind it; a wall crossing it at 20°.
  const auto wall = [&](double yaw_deg, double distance_m) {
    const double yaw = yaw_deg * M_PI / 180.0;
    return facade::Plane::fromMetric({Eigen::Vector3d(std::sin(yaw), 0.0, std::cos(yaw)), distance_m}, calibration);
  };
  const facade::Plane a = wall(30.0, 8.0);
  const facade::Plane behind(a.a(), a.b(), a.c() - 1.0);
  const facade::Plane crossing = wall(50.0, 8.0);
  std::vector<facade::PlaneFit> fits{noisyFit(a, 0, 60, 50, 150, 1), noisyFit(behind, 200, 260, 50, 150, 2),
                                     noisyFit(a, 80, 140, 50, 150, 3), noisyFit(crossing, 300, 360, 50, 150, 4),
                                     noisyFit(a, 150, 190, 50, 150, 5)};
  const std::vector<facade::Plane> planes{a, behind, a, crossing, a};
  const std::vector<int> groups = facade::groupCoplanarFacades(fits, planes, calibration, 100.0, 60.0, 6.0, 1.5);
  EXPECT_EQ(groups, (std::vector<int>{0, 1, 0, 2, 0}));
  EXPECT_EQ(fits[0].count(), 3u * 100u * 60u - 100u * 20u);  // the three pieces' pixels in the first one's fit
  facade::Plane merged;
  ASSERT_TRUE(fits[0].solve(merged));
  EXPECT_LT(facade::dihedralAngleDeg(merged.metric(calibration).normal, a.metric(calibration).normal), 0.2);
  // Pieces of one wall with a local bias of half the noise, as SGBM leaves them, are one facade; the wall 1 px
  // behind is not, however wide the pieces' angle bound.
  const facade::Plane biased(a.a(), a.b(), a.c() + 0.1);
  std::vector<facade::PlaneFit> pieces{noisyFit(a, 0, 60, 50, 150, 6), noisyFit(biased, 80, 140, 50, 150, 7),
                                       noisyFit(behind, 200, 260, 50, 150, 8)};
  EXPECT_EQ(facade::groupCoplanarFacades(pieces, {a, biased, behind}, calibration, 100.0, 90.0, 6.0, 1.5),
            (std::vector<int>{0, 0, 1}));
  // Without a calibration the (u, v, -D) normals decide.
  std::vector<facade::PlaneFit> again{noisyFit(a, 0, 60, 50, 150, 1), noisyFit(a, 80, 140, 50, 150, 3)};
  EXPECT_EQ(facade::groupCoplanarFacades(again, {a, a}, std::nullopt, 100.0, 60.0, 6.0, 1.5), (std::vector<int>{0, 0}));
  EXPECT_THROW(facade::groupCoplanarFacades(again, {a}, std::nullopt, 100.0, 60.0, 6.0, 1.5), facade::InputError);
}

TEST(GroupCoplanarFacades, AGroupIsJudgedByItsPiecesOwnNoise)
{
  // Three pieces side by side on one slope, ±0.2 px of checkerboard noise, the second 0.2 px and the third 0.8 px off
  // the first's plane. The first two merge (one plane costs little over their noise); the third, judged against the
  // pieces' own noise, stays apart, where judged against the grown fit of the first two (whose residual holds their
  // 0.2 px step) it merged too.
  const auto piece = [](double c, int u0, int u1) {
    facade::PlaneFit fit;
    for (int v = 50; v < 150; ++v)
      for (int u = u0; u < u1; ++u)
        fit.add(u, v, 0.02 * u + c + (((u + v) & 1) != 0 ? 0.2 : -0.2));
    return fit;
  };
  std::vector<facade::PlaneFit> fits{piece(20.0, 0, 60), piece(20.2, 60, 120), piece(19.2, 120, 180)};
  const std::vector<facade::Plane> planes(3, facade::Plane(0.02, 0.0, 20.0));
  EXPECT_EQ(facade::groupCoplanarFacades(fits, planes, std::nullopt, 100.0, 90.0, 90.0, 1.5),
            (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(fits[0].count(), 2u * 60u * 100u);
}

TEST(FacadeSegmenter, TheMergeTestAveragesPixelNoiseOverBlocks)
{
  // Two walls 12 m away meeting at 45° in the middle of a 500 × 312 frame, every pixel building, Gaussian noise of
  // 0.3 px independent from pixel to pixel. On the pixels, one plane over both costs less RMS than the noise (the
  // walls' planes are 1-2 px of disparity apart at the frame's edges): merged at merge_max_extra_rms 20. On 16-px
  // block means the noise is 16 times smaller and the crease stands out: two facades.
  const facade::StereoCalibration calibration{412.6, 0.14, 255.9, 155.8};
  const auto wall = [&](double yaw_deg) {
    const double yaw = yaw_deg * M_PI / 180.0;
    return facade::Plane::fromMetric({Eigen::Vector3d(std::sin(yaw), 0.0, std::cos(yaw)), 12.0}, calibration);
  };
  const facade::Plane left = wall(20.0), turned = wall(65.0);
  const facade::Plane right(turned.a(), turned.b(),
                            turned.c() + left.disparityAt(250, 150) - turned.disparityAt(250, 150));
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.3);
  cv::Mat disparity(312, 500, CV_32FC1), probability(312, 500, CV_32FC1, cv::Scalar(1.0f));
  for (int v = 0; v < disparity.rows; ++v)
    for (int u = 0; u < disparity.cols; ++u)
      disparity.at<float>(v, u) = static_cast<float>((u < 250 ? left : right).disparityAt(u, v) + noise(rng));
  FacadeSegmenter::Options options = FacadeSegmenter::Options::defaults(16.0);
  ASSERT_EQ(options.merge_block_px, 16);
  const auto blocks = FacadeSegmenter(options).segment(disparity, probability, calibration);
  ASSERT_EQ(blocks.planes.size(), 2u);
  for (const facade::SegmentedFacade& facade : blocks.planes) {
    double mean_u = 0.0;
    for (const int i : facade.indices.indices)
      mean_u += i % 500;
    mean_u /= static_cast<double>(facade.indices.indices.size());
    const facade::Plane& truth = mean_u < 250.0 ? left : right;
    EXPECT_LT(facade::dihedralAngleDeg(facade.plane.metric(calibration).normal, truth.metric(calibration).normal), 2.0);
  }
  options.merge_block_px = 1;
  options.split_creases = false;
  EXPECT_EQ(FacadeSegmenter(options).segment(disparity, probability, calibration).planes.size(), 1u);
  // The split, tested on the same pixels, cuts the merged facade at the crease again.
  options.split_creases = true;
  EXPECT_EQ(FacadeSegmenter(options).segment(disparity, probability, calibration).planes.size(), 2u);
}

/// Walls 12 m away, vertical, yawed by yaw_deg, each continuing the previous one at the column where it starts: a
/// 500 × 312 disparity map with SGBM-like noise (a smooth bias of 0.1 px correlated over ~40 px, and 0.2 px
/// independent from pixel to pixel).
struct Creased
{
  std::vector<facade::Plane> walls;
  std::vector<int> starts;  // first column of each wall
  cv::Mat disparity;
};

Creased creasedWalls(const std::vector<double>& yaws_deg, const std::vector<int>& starts, unsigned seed)
{
  const facade::StereoCalibration calibration{412.6, 0.14, 255.9, 155.8};
  Creased out;
  out.starts = starts;
  for (std::size_t i = 0; i < yaws_deg.size(); ++i) {
    const double yaw = yaws_deg[i] * M_PI / 180.0;
    facade::Plane p =
        facade::Plane::fromMetric({Eigen::Vector3d(std::sin(yaw), 0.0, std::cos(yaw)), 12.0}, calibration);
    if (i > 0) {  // meet the previous wall at this wall's first column
      const double step = out.walls.back().disparityAt(starts[i], 150) - p.disparityAt(starts[i], 150);
      p = facade::Plane(p.a(), p.b(), p.c() + step);
    }
    out.walls.push_back(p);
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.2);
  out.disparity = cv::Mat(312, 500, CV_32FC1);
  for (int v = 0; v < 312; ++v)
    for (int u = 0; u < 500; ++u) {
      std::size_t w = 0;
      while (w + 1 < starts.size() && u >= starts[w + 1])
        ++w;
      const double bias = 0.1 * std::sin(u / 40.0 + 1.3 * seed) * std::cos(v / 35.0);
      out.disparity.at<float>(v, u) = static_cast<float>(out.walls[w].disparityAt(u, v) + bias + noise(rng));
    }
  return out;
}

TEST(SplitFacadesAtCreases, CutsOneLabelOverThreeWallsAtTheirCreases)
{
  const facade::StereoCalibration calibration{412.6, 0.14, 255.9, 155.8};
  const Creased scene = creasedWalls({20.0, 60.0, 15.0}, {0, 170, 330}, 1);
  // One label over all three walls and their least-squares plane, as a merge across the creases leaves them.
  cv::Mat facades(312, 500, CV_16UC1, cv::Scalar(1));
  facade::PlaneFit all;
  for (int v = 0; v < 312; ++v)
    for (int u = 0; u < 500; ++u)
      all.add(u, v, scene.disparity.at<float>(v, u));
  std::vector<facade::Plane> planes(1);
  ASSERT_TRUE(all.solve(planes[0]));
  const std::vector<int> parent =
      facade::splitFacadesAtCreases(scene.disparity, planes, facades, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 4);
  ASSERT_EQ(planes.size(), 3u);
  EXPECT_EQ(parent, (std::vector<int>{0, 0, 0}));
  // Left to right: labels 1, 2, 3, each on its wall's plane, changing within a few pixels of the creases.
  const std::vector<std::uint16_t> order{1, 2, 3};
  for (std::size_t w = 0; w < 3; ++w) {
    const facade::Plane& found = planes[order[w] - 1U];
    EXPECT_LT(facade::dihedralAngleDeg(found.metric(calibration).normal, scene.walls[w].metric(calibration).normal),
              2.0)
        << "wall " << w;
  }
  int wrong = 0;
  for (int v = 0; v < 312; ++v)
    for (int u = 0; u < 500; ++u) {
      const std::uint16_t expected = u < 170 ? 1 : u < 330 ? 2 : 3;
      const bool near_crease = std::abs(u - 170) <= 4 || std::abs(u - 330) <= 4;
      if (!near_crease && facades.at<std::uint16_t>(v, u) != expected)
        ++wrong;
    }
  EXPECT_EQ(wrong, 0);
}

TEST(SplitFacadesAtCreases, LeavesOneWallAndSmallFacadesWhole)
{
  // One wall with the same noise is not cut; nor is a crease seen on a small facade's few blocks (the F bound),
  // nor anything with one piece allowed. Pixels of other facades and of none stay as they were.
  const Creased wall = creasedWalls({35.0}, {0}, 2);
  cv::Mat facades(312, 500, CV_16UC1, cv::Scalar(1));
  facades(cv::Rect(0, 0, 500, 40)).setTo(0);
  std::vector<facade::Plane> planes{wall.walls[0]};
  EXPECT_EQ(facade::splitFacadesAtCreases(wall.disparity, planes, facades, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 4),
            (std::vector<int>{0}));
  EXPECT_EQ(planes.size(), 1u);
  EXPECT_EQ(cv::countNonZero(facades == 1), 500 * 272);

  const Creased corner = creasedWalls({20.0, 70.0}, {0, 250}, 3);
  cv::Mat small(312, 500, CV_16UC1, cv::Scalar(0));
  small(cv::Rect(0, 0, 200, 312)).setTo(1);    // facade 1: the first wall only
  small(cv::Rect(226, 140, 48, 48)).setTo(2);  // facade 2: 48 × 48 px across the crease, 9 blocks
  const cv::Mat before = small.clone();
  std::vector<facade::Plane> two{corner.walls[0], corner.walls[0]};
  EXPECT_EQ(facade::splitFacadesAtCreases(corner.disparity, two, small, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 4),
            (std::vector<int>{0, 1}));
  EXPECT_EQ(cv::countNonZero(small != before), 0);

  // The whole corner as one facade: cut in two with four pieces allowed, whole with one, or when the caller refuses
  // a piece's plane.
  cv::Mat whole(312, 500, CV_16UC1, cv::Scalar(1));
  std::vector<facade::Plane> one{corner.walls[0]};
  EXPECT_EQ(facade::splitFacadesAtCreases(corner.disparity, one, whole, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 1).size(), 1u);
  EXPECT_EQ(cv::countNonZero(whole != 1), 0);
  const facade::Plane second = corner.walls[1];
  const auto notTheSecondWall = [&](const facade::Plane& p) { return std::abs(p.a() - second.a()) > 0.002; };
  EXPECT_EQ(
      facade::splitFacadesAtCreases(corner.disparity, one, whole, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 4, notTheSecondWall)
          .size(),
      1u);
  EXPECT_EQ(cv::countNonZero(whole != 1), 0);
  EXPECT_EQ(one[0].coefficients(), corner.walls[0].coefficients());
  EXPECT_EQ(facade::splitFacadesAtCreases(corner.disparity, one, whole, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 4),
            (std::vector<int>{0, 0}));
  EXPECT_EQ(cv::countNonZero(whole(cv::Rect(0, 0, 240, 312)) != 1), 0);
  EXPECT_EQ(cv::countNonZero(whole(cv::Rect(260, 0, 240, 312)) != 2), 0);

  EXPECT_THROW(facade::splitFacadesAtCreases(corner.disparity, one, small, 1.5, 0.5, 0, 0.7, 40.0, 0.1, 4),
               facade::InputError);
  cv::Mat wrong_type(312, 500, CV_8UC1, cv::Scalar(1));
  EXPECT_THROW(facade::splitFacadesAtCreases(corner.disparity, one, wrong_type, 1.5, 0.5, 16, 0.7, 40.0, 0.1, 4),
               facade::InputError);
}

TEST(FacadeSegmenter, FacadesGrowOntoThePixelsTheirPlanesExplain)
{
  // Two walls side by side (columns 0-19 and 20-39, the second 4 px of disparity nearer), a car 3 px in front of the
  // first wall's lower rows, sky without disparity above row 5, and the road (P = 0) below row 25.
  const int width = 40, height = 30;
  const facade::Plane left(0.05, 0.0, 20.0), right(-0.05, 0.0, 25.0);
  cv::Mat disparity(height, width, CV_32FC1), probability(height, width, CV_32FC1, cv::Scalar(0.3f));
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const facade::Plane& wall = u < 20 ? left : right;
      float d = static_cast<float>(wall.disparityAt(u, v));
      if (v < 5)
        d = std::numeric_limits<float>::quiet_NaN();
      else if (u >= 4 && u < 12 && v >= 18 && v < 25)
        d += 3.0f;
      disparity.at<float>(v, u) = d;
      if (v >= 25)
        probability.at<float>(v, u) = 0.0f;
    }
  cv::Mat facades(height, width, CV_16UC1, cv::Scalar(0));
  facades.at<std::uint16_t>(10, 15) = 1;  // one seed pixel on each wall
  facades.at<std::uint16_t>(10, 30) = 2;
  cv::Mat before = facades.clone();
  const std::size_t grown = facade::growFacades(disparity, probability, {left, right}, 1.0, 0.2, facades);
  EXPECT_EQ(grown, static_cast<std::size_t>(cv::countNonZero(facades)) - 2u);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const bool car = u >= 4 && u < 12 && v >= 18 && v < 25;
      const int expected = v < 5 || v >= 25 || car ? 0 : u < 20 ? 1 : 2;
      ASSERT_EQ(facades.at<std::uint16_t>(v, u), expected) << u << ", " << v;
    }
  // A gate above every probability grows nothing; a band wide enough to take the car's step takes the car too.
  cv::Mat none = before.clone();
  EXPECT_EQ(facade::growFacades(disparity, probability, {left, right}, 1.0, 0.5, none), 0u);
  EXPECT_EQ(cv::countNonZero(none != before), 0);
  cv::Mat wide = before.clone();
  facade::growFacades(disparity, probability, {left, right}, 3.5, 0.2, wide);
  EXPECT_EQ(wide.at<std::uint16_t>(20, 8), 1);
  // Where two facades reach a pixel in the same step, the lower label takes it; labels are never overwritten.
  const facade::Plane flat(0.0, 0.0, 10.0);
  cv::Mat even(1, 5, CV_32FC1, cv::Scalar(10.0f)), pair(1, 5, CV_16UC1, cv::Scalar(0));
  pair.at<std::uint16_t>(0, 0) = 2;
  pair.at<std::uint16_t>(0, 4) = 1;
  facade::growFacades(even, cv::Mat(1, 5, CV_32FC1, cv::Scalar(1.0f)), {flat, flat}, 1.0, 0.2, pair);
  EXPECT_EQ(pair.at<std::uint16_t>(0, 1), 2);
  EXPECT_EQ(pair.at<std::uint16_t>(0, 2), 1);
  EXPECT_EQ(pair.at<std::uint16_t>(0, 3), 1);
  cv::Mat bad = before.clone();
  bad.at<std::uint16_t>(0, 0) = 3;
  EXPECT_THROW(facade::growFacades(disparity, probability, {left, right}, 1.0, 0.2, bad), facade::InputError);
}

TEST(FacadeSegmenter, VerticalityPriorOffersOnlyStandingPlanes)
{
  // P(building) that calls the road building too: without the prior the road's candidate can become a facade.
  cv::Mat truth = scene().building.clone();
  truth.rowRange(truth.rows * 3 / 4, truth.rows).setTo(255);
  const cv::Mat probability = facade::noisyBuildingProbability(truth);
  FacadeSegmenter::Options options = FacadeSegmenter::Options::defaults(16.0);
  options.max_facade_tilt_deg = 90.0;
  const auto free = FacadeSegmenter(options).segment(scene().disparity, probability, scene().calibration);
  options.max_facade_tilt_deg = 25.0;
  const auto prior = FacadeSegmenter(options).segment(scene().disparity, probability, scene().calibration);
  ASSERT_TRUE(prior.ground.has_value());
  const auto maxTilt = [&](const facade::FacadeSegmentation& r) {
    double worst = 0.0;
    for (const auto& f : r.planes)
      worst = std::max(worst, r.ground->tiltFromVerticalDeg(f.plane.metric(scene().calibration).normal));
    return worst;
  };
  EXPECT_GT(maxTilt(free), 60.0);  // the road became a facade
  EXPECT_LE(maxTilt(prior), 25.0);
  EXPECT_FALSE(prior.planes.empty());
  // Without a calibration there is no up direction: the prior does nothing.
  EXPECT_NO_THROW(FacadeSegmenter(options).segment(scene().disparity, probability));
  EXPECT_THROW(
      FacadeSegmenter(options).segment(scene().disparity, probability, scene().calibration, Eigen::Vector3d::Zero()),
      facade::InputError);
}

TEST(FacadeSegmenter, ACoarserLatticeFindsTheSameFacades)
{
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  const auto segment = [&](const char* spec) {
    return FacadeSegmenter(FacadeSegmenter::Options::fromSpec(spec, 16.0))
        .segment(scene().disparity, probability, scene().calibration);
  };
  const facade::FacadeSegmentation pixels = segment("default");
  const facade::FacadeSegmentation blocks = segment("default{lattice_step=2}");
  ASSERT_EQ(blocks.facades.size(), pixels.facades.size());
  // The masks agree but for pixels along their boundaries.
  const int building = cv::countNonZero(pixels.building);
  EXPECT_LT(cv::countNonZero(pixels.building != blocks.building), building / 33);
  // Each facade of the pixels' segmentation has one of the blocks' over nearly all its pixels, with its plane.
  ASSERT_FALSE(pixels.planes.empty());
  for (const facade::SegmentedFacade& f : pixels.planes) {
    if (f.indices.indices.size() < 2000)
      continue;
    std::vector<int> overlap(blocks.planes.size() + 1, 0);
    for (const auto index : f.indices.indices)
      ++overlap[blocks.facades.ptr<std::uint16_t>()[index]];
    const auto best = static_cast<std::size_t>(std::max_element(overlap.begin() + 1, overlap.end()) - overlap.begin());
    ASSERT_GE(best, 1U);
    EXPECT_GT(overlap[best], 0.95 * static_cast<double>(f.indices.indices.size())) << "facade " << f.id;
    const facade::Plane& p = f.plane;
    const facade::Plane& q = blocks.planes[best - 1].plane;
    EXPECT_LT(facade::dihedralAngleDeg(p.metric(scene().calibration).normal, q.metric(scene().calibration).normal),
              0.5)
        << "facade " << f.id;
    EXPECT_NEAR(q.disparityAt(250, 150), p.disparityAt(250, 150), 0.05) << "facade " << f.id;
  }
  // A probability outside [0, 1] is refused on the pixels, not averaged away over a block.
  cv::Mat bad = probability.clone();
  bad.at<float>(11, 7) = 1.5f;
  EXPECT_THROW(FacadeSegmenter(FacadeSegmenter::Options::fromSpec("default{lattice_step=2}", 16.0))
                   .segment(scene().disparity, bad, scene().calibration),
               facade::InputError);
}

TEST(FacadeSegmenter, RejectsMismatchedInputs)
{
  FacadeSegmenter segmenter(FacadeSegmenter::Options::defaults(16.0));
  const cv::Mat probability = facade::noisyBuildingProbability(scene().building);
  EXPECT_THROW(segmenter.segment(scene().disparity, probability(cv::Rect(0, 0, 100, 100)).clone()), facade::InputError);
  cv::Mat as_bytes;
  probability.convertTo(as_bytes, CV_8U, 255.0);
  EXPECT_THROW(segmenter.segment(scene().disparity, as_bytes), facade::InputError);
  EXPECT_THROW(segmenter.segment(cv::Mat(), probability), facade::InputError);
  EXPECT_THROW(FacadeSegmenter::Options::preset("fast", 16.0), facade::InputError);
}

TEST(FacadeSegmenter, SpecChangesNamedFieldsOfAPreset)
{
  using Options = FacadeSegmenter::Options;
  const Options plain = Options::fromSpec("default", 16.0);
  EXPECT_TRUE(plain.merge_coplanar);
  const Options changed =
      Options::fromSpec("default{merge_coplanar=0;labeler.gamma_mid=2.5;labeler.refit_iterations=1}", 16.0);
  EXPECT_FALSE(changed.merge_coplanar);
  EXPECT_EQ(changed.labeler.gamma_mid, 2.5);
  EXPECT_EQ(changed.labeler.refit_iterations, 1);
  EXPECT_EQ(changed.max_facade_tilt_deg, plain.max_facade_tilt_deg);  // the rest is the preset's
  EXPECT_EQ(Options::fromSpec("paper{max_facade_tilt_deg=30}", 16.0).labeler.gamma_mid, 10.0);
  const Options grown = Options::fromSpec(
      "default{grow_facades=1;grow_band_px=0.75;grow_min_probability=0.3;labeler.refit_inlier_px=1}", 16.0);
  EXPECT_TRUE(grown.grow_facades);
  EXPECT_EQ(grown.grow_band_px, 0.75);
  EXPECT_EQ(grown.grow_min_probability, 0.3);
  EXPECT_EQ(grown.labeler.refit_inlier_px, 1.0);
  const Options fast = Options::fromSpec("default{classify_level=2;merge_block_px=8}", 16.0);
  EXPECT_EQ(fast.classify_level, 2);
  EXPECT_EQ(fast.merge_block_px, 8);
  EXPECT_EQ(plain.classify_level, 0);
  EXPECT_EQ(plain.lattice_step, 1);
  EXPECT_EQ(Options::fromSpec("paper", 16.0).lattice_step, 1);
  EXPECT_EQ(Options::fromSpec("default{lattice_step=2}", 16.0).lattice_step, 2);
  for (const char* bad :
       {"fast", "default{", "default{merge_coplanar}", "default{nothing=1}", "default{labeler.gamma_mid=0x10}",
        "default{labeler.gamma_mid=2px}", "default{labeler.refit_iterations=1.5}", "default{merge_coplanar=yes}",
        "default{labeler.gamma_mid=-1}", "default{labeler.gamma_mid=1e999}", "default{grow_band_px=0}",
        "default{grow_min_probability=1.5}", "default{labeler.refit_inlier_px=-1}", "default{classify_level=-1}",
        "default{merge_block_px=0}", "default{lattice_step=0}", "default{lattice_step=9}",
        "default{lattice_step=1.5}"})
    EXPECT_THROW(Options::fromSpec(bad, 16.0), facade::InputError) << bad;
}

TEST(NoisyBuildingProbability, IsSeededAndSidesWithTheTruth)
{
  facade::ProbabilityNoise noise;
  noise.seed = 3;
  const cv::Mat a = facade::noisyBuildingProbability(scene().building, noise);
  const cv::Mat b = facade::noisyBuildingProbability(scene().building, noise);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::mean(a, scene().building)[0], 0.6);
  EXPECT_LT(cv::mean(a, scene().building == 0)[0], 0.4);
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(a, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
}

}  // namespace
