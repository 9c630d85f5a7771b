#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <thread>
#include <utility>

#include <gtest/gtest.h>

#include "facade/errors.h"
#include "facade/plane_candidates.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"

namespace {

using Extractor = facade::PlaneCandidateExtractor;
const facade::StereoCalibration kCalib{412.6, 0.14, 255.9, 155.8};
const float kNaN = std::numeric_limits<float>::quiet_NaN();

facade::MetricPlane facadeAt(double yaw_deg, double distance_m)
{
  const double yaw = yaw_deg * M_PI / 180.0;
  return {Eigen::Vector3d(std::sin(yaw), 0.0, std::cos(yaw)), distance_m};
}

// Two facades side by side above a ground plane, noise σ = 0.1 px quantised to 1/16 px, 10 % dropouts.
struct HandScene
{
  cv::Mat disparity;
  std::vector<facade::MetricPlane> truth;
};

HandScene makeScene(unsigned seed)
{
  HandScene scene;
  scene.truth = {facadeAt(25.0, 9.0), facadeAt(-35.0, 11.0), {Eigen::Vector3d::UnitY(), 1.3}};
  std::vector<facade::Plane> planes;
  for (const auto& m : scene.truth)
    planes.push_back(facade::Plane::fromMetric(m, kCalib));
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  scene.disparity = cv::Mat(312, 500, CV_32FC1);
  for (int v = 0; v < 312; ++v)
    for (int u = 0; u < 500; ++u) {
      const int which = v >= 200 ? 2 : (u < 240 ? 0 : 1);
      const double d = std::round((planes[which].disparityAt(u, v) + noise(rng)) * 16.0) / 16.0;
      scene.disparity.at<float>(v, u) = (unit(rng) < 0.1 || d <= 0) ? kNaN : static_cast<float>(d);
    }
  return scene;
}

double bestAngleDeg(const facade::PlaneCandidates& found, const facade::MetricPlane& truth)
{
  double best = 180.0;
  for (const auto& c : found.planes)
    best = std::min(best, facade::dihedralAngleDeg(c.plane.metric(kCalib).normal, truth.normal));
  return best;
}

TEST(PlaneCandidateExtractor, FindsEveryPlaneOfAHandMadeScene)
{
  const HandScene scene = makeScene(1);
  Extractor extractor(Extractor::Options::defaults(16.0));
  const auto found = extractor.extract(scene.disparity, kCalib);
  ASSERT_GE(found.planes.size(), 3u);
  for (const auto& truth : scene.truth)
    EXPECT_LT(bestAngleDeg(found, truth), 1.0);
  // The first round samples 2000 pixels; the second at most as many among the pixels left unsupported.
  EXPECT_GE(found.samples.size(), 2000u);
  EXPECT_LE(found.samples.size(), 4000u);
  EXPECT_GT(found.usable_samples, 1800u);
  EXPECT_GE(found.clustered_samples, static_cast<std::size_t>(0.9 * found.usable_samples));
}

TEST(PlaneCandidateExtractor, EveryFormOfACandidateAgrees)
{
  const HandScene scene = makeScene(2);
  const auto options = Extractor::Options::defaults(16.0);
  const auto found = Extractor(options).extract(scene.disparity, kCalib);
  ASSERT_FALSE(found.planes.empty());
  for (const auto& c : found.planes) {
    EXPECT_EQ(c.id, &c - found.planes.data() + 1);
    const pcl::ModelCoefficients coefficients = c.plane.toModelCoefficients(options.depth_scale);
    ASSERT_EQ(coefficients.values.size(), 4u);
    const auto from_model = facade::Plane::fromUvdCoefficients(
        Eigen::Vector4d(coefficients.values[0], coefficients.values[1], coefficients.values[2], coefficients.values[3]),
        options.depth_scale);
    EXPECT_NEAR(from_model.disparityAt(250, 150), c.plane.disparityAt(250, 150), 1e-3);
    ASSERT_NO_THROW(c.plane.metric(kCalib));
    EXPECT_GT(c.plane.metric(kCalib).distance_m, 0.0);
    EXPECT_TRUE(c.covariance.allFinite());
    EXPECT_GT(c.covariance.determinant(), 0.0);
    // With the refit the plane is the least-squares fit of the support less the pixels of its crossing strips, the
    // fit its covariance describes (times the factor for a support chosen by the threshold, plane_fit.h).
    EXPECT_TRUE(std::is_sorted(c.fit_left_out.indices.begin(), c.fit_left_out.indices.end()));
    EXPECT_TRUE(std::includes(c.support.indices.begin(), c.support.indices.end(), c.fit_left_out.indices.begin(),
                              c.fit_left_out.indices.end()));
    facade::PlaneFit support_fit;
    for (const auto i : c.support.indices)
      if (!std::binary_search(c.fit_left_out.indices.begin(), c.fit_left_out.indices.end(), i))
        support_fit.add(i % 500, i / 500, scene.disparity.at<float>(i / 500, i % 500));
    facade::Plane refitted;
    Eigen::Matrix3d covariance;
    double rms_px = 0.0;
    ASSERT_TRUE(support_fit.solve(refitted, covariance, rms_px));
    EXPECT_LT((refitted.coefficients() - c.plane.coefficients()).cwiseAbs().maxCoeff(), 1e-9);
    const double factor = facade::bandLimitedCovarianceFactor(rms_px, found.threshold_px);
    EXPECT_GE(factor, 1.0);
    EXPECT_LT((factor * covariance - c.covariance).cwiseAbs().maxCoeff(), 1e-9 * c.covariance.cwiseAbs().maxCoeff());
    EXPECT_LT(c.residual_rms_px, found.threshold_px);
    // Consensus set: sampled lattice pixels.
    for (const auto i : c.sample_inliers.indices)
      EXPECT_TRUE(std::binary_search(found.samples.begin(), found.samples.end(), i));
  }
  // Support: disjoint, valid pixels within the inlier threshold of their own plane, most of the frame.
  const cv::Mat labels = facade::supportLabels(found);
  ASSERT_EQ(labels.size(), scene.disparity.size());
  std::size_t labelled = 0, support_total = 0;
  for (const auto& c : found.planes) {
    support_total += c.support.indices.size();
    for (const auto i : c.support.indices) {
      const int u = i % 500, v = i / 500;
      const float d = scene.disparity.at<float>(v, u);
      ASSERT_TRUE(std::isfinite(d));
      EXPECT_LT(c.plane.residualPx(u, v, d), found.threshold_px);
      EXPECT_EQ(labels.at<std::uint16_t>(v, u), c.id);
    }
  }
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u)
      labelled += labels.at<std::uint16_t>(v, u) != 0 ? 1 : 0;
  EXPECT_GT(labelled, 0.85 * facade::countValidDisparities(scene.disparity));
  EXPECT_EQ(labelled, support_total);  // disjoint supports
}

// A wall 10 m ahead, with a bumpy "tree crown" beside it whose disparity crosses the wall's extended plane, and a
// smooth bump in front of the wall whose rim touches the wall's band.
TEST(PlaneCandidateExtractor, RefitKeepsClutterOutOfTheSupport)
{
  const facade::Plane wall = facade::Plane::fromMetric(facadeAt(30.0, 10.0), kCalib);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.1);
  cv::Mat d(312, 500, CV_32FC1, cv::Scalar(kNaN));
  cv::Mat is_clutter(312, 500, CV_8UC1, cv::Scalar(0));
  for (int v = 20; v < 300; ++v)
    for (int u = 0; u < 500; ++u) {
      double truth = wall.disparityAt(u, v);
      const double crown = std::hypot(u - 80.0, v - 80.0);  // disconnected from the wall: the wall starts at u = 160
      if (u < 160 && crown > 60.0)
        continue;
      const double bump = std::hypot(u - 350.0, v - 200.0);
      if (u < 160) {
        truth += 0.3 * std::cos(crown / 60.0 * M_PI / 2.0) + 0.15 * std::sin(u * 0.3) * std::sin(v * 0.25);
        is_clutter.at<std::uint8_t>(v, u) = 1;
      } else if (bump < 40.0) {
        truth += 0.6 * (1.0 - bump * bump / 1600.0);
        is_clutter.at<std::uint8_t>(v, u) = 1;
      }
      d.at<float>(v, u) = static_cast<float>(std::round((truth + noise(rng)) * 16.0) / 16.0);
    }
  const auto clutterShare = [&](const Extractor::Options& options) {
    const auto found = Extractor(options).extract(d, kCalib);
    EXPECT_FALSE(found.planes.empty());
    if (found.planes.empty())
      return 1.0;
    const auto& best = found.planes.front();
    EXPECT_LT(facade::dihedralAngleDeg(best.plane.metric(kCalib).normal, wall.metric(kCalib).normal), 1.0);
    std::size_t clutter = 0;
    for (const auto i : best.support.indices)
      clutter += is_clutter.ptr<std::uint8_t>()[i];
    return static_cast<double>(clutter) / static_cast<double>(best.support.indices.size());
  };
  auto options = Extractor::Options::defaults(16.0);
  const double gated = clutterShare(options);
  EXPECT_LT(gated, 0.02);
  options.refit.smoothing_px = 0;  // the raw-residual band alone keeps much of the clutter
  const double ungated = clutterShare(options);
  std::printf("clutter share of the wall's support: %.4f with the local-mean gate and regions, %.4f without the gate\n",
              gated, ungated);
  EXPECT_GT(ungated, 3.0 * gated);
}

// A near wall on the left, the ground, and on the right the convex corner of a far building: two walls 80° apart,
// 22 m away, with sky around them (\p corner false: the first far wall alone, across the same pixels). Noise σ = 0.2
// px, quantised to 1/16 px. At 2 px of disparity the two far walls stay within the inlier threshold of one plane
// through both.
struct CornerScene
{
  cv::Mat disparity;
  cv::Mat wall;  ///< 1: near wall, 2, 3: the far walls, 0: ground or sky
  facade::MetricPlane near_wall, left, right;
};

CornerScene makeCorner(unsigned seed, bool corner = true)
{
  CornerScene scene;
  scene.near_wall = facadeAt(20.0, 8.0);
  scene.left = facadeAt(50.0, 22.0);
  scene.right = facadeAt(corner ? -30.0 : 50.0, 22.0);
  const facade::Plane near_wall = facade::Plane::fromMetric(scene.near_wall, kCalib);
  const facade::Plane left = facade::Plane::fromMetric(scene.left, kCalib);
  const facade::Plane right = facade::Plane::fromMetric(scene.right, kCalib);
  const facade::Plane ground = facade::Plane::fromMetric({Eigen::Vector3d::UnitY(), 1.3}, kCalib);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.2);
  scene.disparity = cv::Mat(312, 500, CV_32FC1, cv::Scalar(kNaN));
  scene.wall = cv::Mat(312, 500, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 312; ++v)
    for (int u = 0; u < 500; ++u) {
      double truth = kNaN;
      std::uint8_t wall = 0;
      if (v >= 200) {
        truth = ground.disparityAt(u, v);
      } else if (u < 200) {
        truth = near_wall.disparityAt(u, v), wall = 1;
      } else if (u >= 260 && u < 420 && v >= 40) {
        // Seen from outside, a convex corner shows the farther wall at each pixel.
        const double dl = left.disparityAt(u, v), dr = right.disparityAt(u, v);
        truth = std::min(dl, dr), wall = dl < dr ? 2 : 3;
      }
      scene.wall.at<std::uint8_t>(v, u) = wall;
      if (std::isfinite(truth))
        scene.disparity.at<float>(v, u) = static_cast<float>(std::round((truth + noise(rng)) * 16.0) / 16.0);
    }
  return scene;
}

/// The `default` candidates of \p scene without and with the split step.
std::pair<facade::PlaneCandidates, facade::PlaneCandidates> withoutAndWithSplit(const CornerScene& scene, unsigned seed)
{
  auto options = Extractor::Options::defaults(16.0);
  options.seed = seed;
  options.split.enabled = false;
  auto without = Extractor(options).extract(scene.disparity, kCalib);
  options.split.enabled = true;
  return {std::move(without), Extractor(options).extract(scene.disparity, kCalib)};
}

TEST(PlaneCandidateExtractor, SplitSeparatesTwoFarWallsSharingACandidate)
{
  double sum_with = 0.0;
  constexpr int kSeeds = 5;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const CornerScene scene = makeCorner(seed);
    const auto [without, with] = withoutAndWithSplit(scene, seed);
    // Measured: without the split one candidate 13-50° off both walls holds them (about 30° on four seeds of five);
    // with it each wall has its own candidate, 0.5-2.5° off, and the near wall keeps its plane.
    std::printf("seed %u: best angles left / right %.2f° / %.2f° without the split, %.2f° / %.2f° with it\n", seed,
                bestAngleDeg(without, scene.left), bestAngleDeg(without, scene.right), bestAngleDeg(with, scene.left),
                bestAngleDeg(with, scene.right));
    EXPECT_GT(bestAngleDeg(without, scene.left), 10.0);
    EXPECT_GT(bestAngleDeg(without, scene.right), 10.0);
    EXPECT_LT(bestAngleDeg(with, scene.left), 5.0);
    EXPECT_LT(bestAngleDeg(with, scene.right), 5.0);
    EXPECT_LT(bestAngleDeg(with, scene.near_wall), 1.0);
    sum_with += bestAngleDeg(with, scene.left) + bestAngleDeg(with, scene.right);
    // The candidate holding most of each far wall is its own plane, not the other wall's.
    for (const std::uint8_t wall : {2, 3}) {
      const facade::PlaneCandidate* owner = nullptr;
      std::size_t most = 0;
      for (const auto& c : with.planes) {
        std::size_t on = 0;
        for (const auto i : c.support.indices)
          on += scene.wall.ptr<std::uint8_t>()[i] == wall ? 1 : 0;
        if (on > most)
          most = on, owner = &c;
      }
      ASSERT_NE(owner, nullptr);
      const auto& truth = wall == 2 ? scene.left : scene.right;
      EXPECT_LT(facade::dihedralAngleDeg(owner->plane.metric(kCalib).normal, truth.normal), 5.0)
          << "wall " << int(wall);
    }
  }
  EXPECT_LT(sum_with / (2 * kSeeds), 2.0);
}

TEST(PlaneCandidateExtractor, SplitLeavesASingleFarWallAlone)
{
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const CornerScene scene = makeCorner(seed, false);
    const auto [without, with] = withoutAndWithSplit(scene, seed);
    ASSERT_EQ(with.planes.size(), without.planes.size());
    for (std::size_t k = 0; k < with.planes.size(); ++k)
      EXPECT_EQ(with.planes[k].plane.coefficients(), without.planes[k].plane.coefficients());
    EXPECT_LT(bestAngleDeg(with, scene.left), 2.0);
  }
}

TEST(PlaneCandidateExtractor, SameSeedSameCandidates)
{
  const HandScene scene = makeScene(3);
  auto options = Extractor::Options::defaults(16.0);
  const auto a = Extractor(options).extract(scene.disparity);
  const auto b = Extractor(options).extract(scene.disparity);
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i)
    EXPECT_EQ(a.planes[i].plane.coefficients(), b.planes[i].plane.coefficients());
  options.seed = 99;
  EXPECT_NE(Extractor(options).extract(scene.disparity).samples, a.samples);
}

TEST(PlaneCandidateExtractor, AReusedExtractorGivesWhatNewOnesGive)
{
  // An extractor keeps its full-frame buffers between calls: frames of two sizes in turn, from a disparity map or
  // a cloud, must come out as they do from a new extractor, and so must a copy's (which has buffers of its own). A
  // frame with no valid pixel among them finds the buffers of the frame before, of its own size, and must not use them.
  const HandScene scene = makeScene(4);
  const cv::Mat small = scene.disparity(cv::Rect(100, 50, 300, 250)).clone();
  const cv::Mat invalid(scene.disparity.size(), CV_32FC1, cv::Scalar(kNaN));
  const auto options = Extractor::Options::defaults(16.0);
  Extractor reused(options);
  Extractor copy = reused;
  const auto same = [](const facade::PlaneCandidates& got, const facade::PlaneCandidates& expected) {
    ASSERT_EQ(got.planes.size(), expected.planes.size());
    for (std::size_t i = 0; i < got.planes.size(); ++i) {
      EXPECT_EQ(got.planes[i].plane.coefficients(), expected.planes[i].plane.coefficients());
      EXPECT_EQ(got.planes[i].support.indices, expected.planes[i].support.indices);
    }
    EXPECT_EQ(got.samples, expected.samples);
  };
  for (int round = 0; round < 2; ++round)
    for (const cv::Mat& disparity : {scene.disparity, invalid, small}) {
      const auto expected = Extractor(options).extract(disparity, kCalib);
      same((round == 0 ? reused : copy).extract(disparity, kCalib), expected);
      const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(
          facade::uvdCloudFromDisparity(disparity, options.depth_scale));
      same(reused.extract(cloud, kCalib), expected);
    }
}

TEST(PlaneCandidateExtractor, CopiesInTwoThreadsAgree)
{
  // Each copy owns its workspace: two threads, each on its own copy of one extractor, on frames of two sizes, give
  // what a new extractor gives.
  const HandScene scene = makeScene(5);
  const cv::Mat small = scene.disparity(cv::Rect(50, 20, 400, 280)).clone();
  const auto options = Extractor::Options::defaults(16.0);
  Extractor original(options);
  const auto expected_full = Extractor(options).extract(scene.disparity);
  const auto expected_small = Extractor(options).extract(small);
  std::vector<facade::PlaneCandidates> full(3), part(3);
  std::thread other([&, copy = original]() mutable {
    for (auto& r : part)
      r = copy.extract(small);
  });
  for (auto& r : full)
    r = original.extract(scene.disparity);
  other.join();
  for (const auto& [got, expected] : {std::pair{&full, &expected_full}, {&part, &expected_small}})
    for (const auto& r : *got) {
      ASSERT_EQ(r.planes.size(), expected->planes.size());
      for (std::size_t i = 0; i < r.planes.size(); ++i)
        EXPECT_EQ(r.planes[i].support.indices, expected->planes[i].support.indices);
    }
}

TEST(PlaneCandidateExtractor, PaperPresetKeepsTheRansacModel)
{
  const HandScene scene = makeScene(4);
  const auto paper = Extractor::Options::paper(16.0);
  EXPECT_FALSE(paper.refit.enabled);
  EXPECT_DOUBLE_EQ(paper.thresholdPx(), 5.0 / 16.0);
  EXPECT_EQ(paper.sampling.sample_count, 2000u);
  EXPECT_DOUBLE_EQ(paper.ransac.clustered_fraction, 0.8);
  const auto found = Extractor(paper).extract(scene.disparity, kCalib);
  ASSERT_FALSE(found.planes.empty());
  // The unrefitted plane is RANSAC's minimal-sample model: it passes within the threshold of three sampled points.
  for (const auto& c : found.planes) {
    int close = 0;
    for (const auto i : c.sample_inliers.indices) {
      const int u = i % 500, v = i / 500;
      close += c.plane.residualPx(u, v, scene.disparity.at<float>(v, u)) < 1e-3 ? 1 : 0;
    }
    EXPECT_GE(close, 3) << "candidate " << c.id;
  }
  EXPECT_THROW(Extractor::Options::preset("tuned", 16.0), facade::InputError);
}

TEST(PlaneCandidateExtractor, StopRules)
{
  const HandScene scene = makeScene(5);
  auto options = Extractor::Options::defaults(16.0);
  options.ransac.max_planes = 1;
  auto found = Extractor(options).extract(scene.disparity);
  EXPECT_EQ(found.planes.size(), 1u);
  EXPECT_EQ(found.stop, facade::CandidateStop::MaxPlanes);

  options = Extractor::Options::defaults(16.0);
  options.ransac.clustered_fraction = 1.0;  // the last samples are noise: the loop ends without consensus
  options.ransac.min_inliers = 200;
  found = Extractor(options).extract(scene.disparity);
  EXPECT_EQ(found.stop, facade::CandidateStop::NoConsensus);
  EXPECT_GE(found.planes.size(), 2u);
}

TEST(PlaneCandidateExtractor, AllInvalidDisparityGivesAnEmptyResult)
{
  const cv::Mat invalid(312, 500, CV_32FC1, cv::Scalar(kNaN));
  const auto found = Extractor().extract(invalid, kCalib);
  EXPECT_TRUE(found.planes.empty());
  EXPECT_TRUE(found.samples.empty());
  EXPECT_EQ(found.stop, facade::CandidateStop::TooFewSamples);
}

TEST(PlaneCandidateExtractor, IsolatedPointsHaveNoNormalsAndNoPlanes)
{
  // Valid pixels only on a sparse 7-px grid: every 5×5 window holds one point, so every normal is NaN.
  cv::Mat sparse(100, 100, CV_32FC1, cv::Scalar(kNaN));
  for (int v = 0; v < 100; v += 7)
    for (int u = 0; u < 100; u += 7)
      sparse.at<float>(v, u) = 10.0f;
  const auto found = Extractor().extract(sparse);
  EXPECT_GT(found.samples.size(), 0u);
  EXPECT_EQ(found.usable_samples, 0u);
  EXPECT_TRUE(found.planes.empty());
}

TEST(PlaneCandidateExtractor, BadInputThrows)
{
  EXPECT_THROW(Extractor().extract(cv::Mat()), facade::InputError);
  EXPECT_THROW(Extractor().extract(cv::Mat(10, 10, CV_8UC3)), facade::InputError);
  auto unorganised = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  unorganised->push_back({1, 2, -3});
  EXPECT_THROW(Extractor().extract(unorganised), facade::InputError);
  EXPECT_THROW(Extractor().extract(cv::Mat(10, 10, CV_32FC1, 1.0f), facade::StereoCalibration{}), facade::InputError);
  auto options = Extractor::Options::defaults(16.0);
  options.ransac.normal_weight = 2.0;
  EXPECT_THROW(Extractor(options).extract(cv::Mat(10, 10, CV_32FC1, 1.0f)), facade::InputError);
  options = Extractor::Options::defaults(16.0);
  options.sampling.window_px = 4;
  EXPECT_THROW(Extractor(options).extract(cv::Mat(10, 10, CV_32FC1, 1.0f)), facade::InputError);
  for (const double share : {-0.01, 1.5}) {
    options = Extractor::Options::defaults(16.0);
    options.refit.min_support_share = share;
    EXPECT_THROW(Extractor(options).extract(cv::Mat(10, 10, CV_32FC1, 1.0f)), facade::InputError);
    options = Extractor::Options::defaults(16.0);
    options.sampling.min_unsupported_share = share;
    EXPECT_THROW(Extractor(options).extract(cv::Mat(10, 10, CV_32FC1, 1.0f)), facade::InputError);
  }
  for (const double tilt : {-1.0, 91.0, std::nan("")}) {
    options = Extractor::Options::defaults(16.0);
    options.split.resplit_max_tilt_deg = tilt;
    EXPECT_THROW(Extractor(options).extract(cv::Mat(10, 10, CV_32FC1, 1.0f)), facade::InputError);
  }
}

TEST(PlaneCandidateExtractor, MinimumSupportIsAShareOfTheFrame)
{
  // default: 300 px at 500×312, and as many times more as a frame has more pixels.
  const auto defaults = Extractor::Options::defaults(16.0);
  EXPECT_EQ(defaults.minSupportPx(500 * 312), 300u);
  EXPECT_EQ(defaults.minSupportPx(1000 * 624), 1200u);
  EXPECT_EQ(defaults.minUnsupportedPx(500 * 312), 2000u);
  EXPECT_EQ(defaults.minUnsupportedPx(1000 * 624), 8000u);
  // A share just above the smallest candidate's support drops that candidate and keeps the others as they were
  // (the drop comes after every refit pass).
  const HandScene scene = makeScene(6);
  auto options = defaults;
  options.refit.min_support_share = 0.0;
  const auto all = Extractor(options).extract(scene.disparity);
  ASSERT_GE(all.planes.size(), 2u);
  const auto smallest = std::min_element(all.planes.begin(), all.planes.end(), [](const auto& a, const auto& b) {
    return a.support.indices.size() < b.support.indices.size();
  });
  options.refit.min_support_share =
      (static_cast<double>(smallest->support.indices.size()) + 0.9) / static_cast<double>(scene.disparity.total());
  const auto fewer = Extractor(options).extract(scene.disparity);
  ASSERT_EQ(fewer.planes.size(), all.planes.size() - 1);
  std::size_t j = 0;
  for (auto i = all.planes.begin(); i != all.planes.end(); ++i) {
    if (i == smallest)
      continue;
    EXPECT_EQ(fewer.planes[j].plane.coefficients(), i->plane.coefficients());
    EXPECT_EQ(fewer.planes[j].support.indices, i->support.indices);
    EXPECT_EQ(fewer.planes[j].id, static_cast<int>(j) + 1);
    ++j;
  }
}

}  // namespace
