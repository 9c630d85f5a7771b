// The refit's split and merge on their own (private header src/candidate_refit.h): one candidate over two planes
// that meet along a column is split into them, one over a single plane is not, the vertical test of the second
// split leaves a tilted pair alone, and the halves of one plane merge back.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "../src/candidate_refit.h"
#include "facade/uvd_cloud.h"

namespace {

using facade::Plane;
using facade::detail::CandidateSet;
using facade::detail::Lattice;
using facade::detail::PassBuffers;
using facade::detail::Refitter;

const facade::StereoCalibration kCalib{412.6, 0.14, 255.9, 155.8};

/// A 500×312 disparity of \p left on u < 250 and \p right beyond, with Gaussian noise of 0.03 px.
cv::Mat twoPlanes(const Plane& left, const Plane& right, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0.0f, 0.03f);
  cv::Mat d(312, 500, CV_32FC1);
  for (int v = 0; v < d.rows; ++v)
    for (int u = 0; u < d.cols; ++u)
      d.at<float>(v, u) = static_cast<float>((u < 250 ? left : right).disparityAt(u, v)) + noise(rng);
  return d;
}

/// The refit on \p disparity from one candidate: the least-squares plane of every pixel.
struct OneCandidate
{
  facade::PlaneCandidateExtractor::Options options = facade::PlaneCandidateExtractor::Options::defaults(16.0);
  Lattice lattice, coarse;
  PassBuffers coarse_buffers, full_buffers;
  CandidateSet set;

  explicit OneCandidate(const cv::Mat& disparity)
  {
    facade::detail::makeLattice(facade::uvdCloudFromDisparity(disparity, options.depth_scale), options.depth_scale,
                                options.refit.smoothing_px, lattice);
    lattice.subsample(2, coarse);
    facade::PlaneFit fit;
    pcl::Indices consensus;
    for (int v = 0; v < disparity.rows; v += 4)
      for (int u = 0; u < disparity.cols; u += 4) {
        fit.add(u, v, disparity.at<float>(v, u));
        consensus.push_back(v * disparity.cols + u);
      }
    Plane plane;
    fit.solve(plane);
    set.append({plane}, {consensus}, options.thresholdPx());
  }

  Refitter refitter() { return Refitter(options, coarse, lattice, coarse_buffers, full_buffers); }
};

double tiltDeg(const Plane& plane)
{
  return std::asin(std::min(1.0, std::abs(plane.metric(kCalib).normal.y()))) * 180.0 / M_PI;
}

// Two far walls meeting at a vertical edge: in disparity a shallow ridge, which one plane fits within the inlier
// threshold (0.25 px at most) but two fit to the noise.
const Plane kLeftWall(0.002, 0.0, 2.0), kRightWall(-0.002, 0.0, 3.0);

TEST(Refitter, SplitsACandidateOverTwoPlanesAtTheirEdge)
{
  OneCandidate scene(twoPlanes(kLeftWall, kRightWall, 1));
  Refitter refitter = scene.refitter();
  refitter.refit(scene.set);
  ASSERT_EQ(scene.set.size(), 1u);
  ASSERT_TRUE(scene.set.fitsCurrent());
  ASSERT_LT(tiltDeg(scene.set[0].plane), 1.0);
  ASSERT_TRUE(refitter.splitCompound(scene.set, kCalib));  // vertical: tested by the second split too
  ASSERT_EQ(scene.set.size(), 2u);
  EXPECT_EQ(scene.set[0].sibling, 1);
  EXPECT_EQ(scene.set[1].sibling, 0);
  // The halves are the two walls, and every consensus sample went to one of them.
  for (const auto& [k, wall] : {std::pair{0, kLeftWall}, {1, kRightWall}})
    for (const auto& [u, v] : {std::pair{50, 50}, {200, 300}})
      EXPECT_NEAR(scene.set[k].plane.disparityAt(u, v), wall.disparityAt(u, v), 0.02) << "half " << k;
  EXPECT_EQ(scene.set[0].consensus.size() + scene.set[1].consensus.size(), 125u * 78u);
  // They stay two after the passes: two planes do not merge.
  refitter.passes(scene.set);
  EXPECT_FALSE(refitter.mergeCoplanar(scene.set));
}

TEST(Refitter, LeavesACandidateOverOnePlaneWhole)
{
  OneCandidate scene(twoPlanes(kLeftWall, kLeftWall, 2));
  Refitter refitter = scene.refitter();
  refitter.refit(scene.set);
  EXPECT_FALSE(refitter.splitCompound(scene.set));
  EXPECT_EQ(scene.set.size(), 1u);
}

TEST(Refitter, TheVerticalTestLeavesATiltedPairAlone)
{
  // The same ridge on planes that lean back 30° and more (disparity growing down the image, as the ground's).
  const Plane left(0.002, 0.012, 1.0), right(-0.002, 0.012, 2.0);
  ASSERT_GT(tiltDeg(left), 30.0);
  OneCandidate scene(twoPlanes(left, right, 3));
  Refitter refitter = scene.refitter();
  refitter.refit(scene.set);
  EXPECT_FALSE(refitter.splitCompound(scene.set, kCalib));
  EXPECT_EQ(scene.set.size(), 1u);
  EXPECT_TRUE(refitter.splitCompound(scene.set));  // without the vertical test it splits
  EXPECT_EQ(scene.set.size(), 2u);
}

TEST(Refitter, HalvesOfOnePlaneMergeBack)
{
  // One plane cut by hand along a coarse column into two candidates (their fits and the owners of the last pass):
  // one plane explains their union as well as two do, and their supports touch.
  OneCandidate scene(twoPlanes(kLeftWall, kLeftWall, 4));
  Refitter refitter = scene.refitter();
  refitter.refit(scene.set);
  const int width = scene.coarse.disparity.cols, cut = width / 2;
  facade::PlaneFit left, right;
  for (int y = 0; y < scene.coarse.disparity.rows; ++y)
    for (int x = 0; x < width; ++x) {
      int& owner = scene.coarse_buffers.owner[static_cast<std::size_t>(y) * width + x];
      if (owner != 0)
        continue;
      (x < cut ? left : right).add(2.0 * x, 2.0 * y, scene.coarse.disparity.at<float>(y, x));
      if (x >= cut)
        owner = 1;
    }
  ASSERT_GT(left.count(), 15000u);
  ASSERT_GT(right.count(), 15000u);
  Plane left_plane, right_plane;
  ASSERT_TRUE(left.solve(left_plane) && right.solve(right_plane));
  scene.set.split(0, left_plane, left, scene.set[0].consensus, right_plane, right, {}, 0.1);
  ASSERT_TRUE(scene.set.fitsCurrent());
  EXPECT_TRUE(refitter.mergeCoplanar(scene.set));
  ASSERT_EQ(scene.set.size(), 1u);
  EXPECT_EQ(scene.set[0].sibling, -1);
  EXPECT_EQ(scene.set[0].fit.count(), left.count() + right.count());
  EXPECT_NEAR(scene.set[0].plane.disparityAt(400, 300), kLeftWall.disparityAt(400, 300), 0.005);
  // A split or merge needs a pass's fits: none until the next pass.
  EXPECT_FALSE(scene.set.fitsCurrent());
  EXPECT_FALSE(refitter.splitCompound(scene.set));
  EXPECT_FALSE(refitter.mergeCoplanar(scene.set));
}

}  // namespace
