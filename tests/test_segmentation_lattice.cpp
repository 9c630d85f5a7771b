#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "../src/segmentation_lattice.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"

namespace {

using facade::Plane;
using facade::detail::Lattice;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(SegmentationLattice, PlanesAgreeAtEveryBlockCentre)
{
  for (const int step : {2, 3, 4}) {
    const Lattice lattice{step, 40, 30};
    const Plane plane(0.031, -0.012, 17.5);
    const Plane coarse = lattice.toCoarse(plane);
    for (int bv = 0; bv < 7; ++bv)
      for (int bu = 0; bu < 10; ++bu) {
        const double u = step * bu + 0.5 * (step - 1), v = step * bv + 0.5 * (step - 1);
        EXPECT_NEAR(coarse.disparityAt(bu, bv), plane.disparityAt(u, v), 1e-12) << step;
      }
    const Plane back = lattice.toFine(coarse);
    EXPECT_NEAR(back.a(), plane.a(), 1e-15);
    EXPECT_NEAR(back.b(), plane.b(), 1e-15);
    EXPECT_NEAR(back.c(), plane.c(), 1e-12);
  }
}

TEST(SegmentationLattice, BlocksAverageValidDisparityAndProbability)
{
  // 5 × 3 at step 2: blocks of 2 × 2, the last column and row partial.
  const Lattice lattice{2, 5, 3};
  cv::Mat d = (cv::Mat_<float>(3, 5) << 10, 12, 20, kNaN, 7,  //
               14, 16, kNaN, kNaN, kNaN,                        //
               30, kNaN, 5, 6, 9);
  const cv::Mat coarse = lattice.coarseDisparity(d);
  ASSERT_EQ(coarse.size(), cv::Size(3, 2));
  EXPECT_FLOAT_EQ(coarse.at<float>(0, 0), 13.0f);   // four valid
  EXPECT_TRUE(std::isnan(coarse.at<float>(0, 1)));  // one of four valid: fewer than half
  EXPECT_FLOAT_EQ(coarse.at<float>(0, 2), 7.0f);    // one of two valid: half
  EXPECT_FLOAT_EQ(coarse.at<float>(1, 0), 30.0f);   // one of two
  EXPECT_FLOAT_EQ(coarse.at<float>(1, 1), 5.5f);
  EXPECT_FLOAT_EQ(coarse.at<float>(1, 2), 9.0f);

  cv::Mat p = (cv::Mat_<float>(3, 5) << 1, 0, 0.5f, 0.5f, 1,  //
               1, 0, 0.25f, 0.75f, 0,                           //
               0, 1, 0, 0, 0.2f);
  const cv::Mat pc = lattice.coarseProbability(p);
  ASSERT_EQ(pc.size(), cv::Size(3, 2));
  EXPECT_FLOAT_EQ(pc.at<float>(0, 0), 0.5f);
  EXPECT_FLOAT_EQ(pc.at<float>(0, 1), 0.5f);
  EXPECT_FLOAT_EQ(pc.at<float>(0, 2), 0.5f);
  EXPECT_FLOAT_EQ(pc.at<float>(1, 0), 0.5f);
  EXPECT_FLOAT_EQ(pc.at<float>(1, 1), 0.0f);
  EXPECT_FLOAT_EQ(pc.at<float>(1, 2), 0.2f);
}

TEST(SegmentationLattice, BlocksComeBackToTheirPixelsWithTheirBoundary)
{
  // 6 × 2 blocks of 4 px, building on the block columns 0-1.
  const Lattice lattice{4, 23, 7};  // the last block column and row partial
  cv::Mat coarse(2, 6, CV_8UC1, cv::Scalar(0));
  coarse.colRange(0, 2).setTo(255);
  const cv::Mat fine = lattice.fine(coarse);
  const cv::Mat boundary = lattice.boundary(coarse);
  ASSERT_EQ(fine.size(), cv::Size(23, 7));
  ASSERT_EQ(boundary.size(), cv::Size(23, 7));
  for (int v = 0; v < 7; ++v)
    for (int u = 0; u < 23; ++u) {
      ASSERT_EQ(fine.at<std::uint8_t>(v, u), u < 8 ? 255 : 0) << u << ", " << v;
      // Block columns 1 and 2 have a block of the other value beside them.
      ASSERT_EQ(boundary.at<std::uint8_t>(v, u) != 0, u >= 4 && u < 12) << u << ", " << v;
    }
}

TEST(SegmentationLattice, LabelBoundariesArePlacedOnThePixels)
{
  // Two walls meeting between u = 12 and 13 (inside block column 3 at step 4), no plane on the rows v >= 12
  // (background).
  const int width = 32, height = 16;
  const Lattice lattice{4, width, height};
  const Plane left(0.5, 0.0, 10.0), right(-0.5, 0.0, 22.5);  // equal at u = 12.5
  cv::Mat d(height, width, CV_32FC1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      d.at<float>(v, u) =
          v >= 12 ? 3.0f : static_cast<float>(u < 13 ? left.disparityAt(u, v) : right.disparityAt(u, v));
  d.at<float>(2, 14) = kNaN;  // no disparity beside the boundary: keeps its block's label
  cv::Mat mask(height, width, CV_8UC1, cv::Scalar(255));
  mask.rowRange(12, height).setTo(0);

  facade::FacadeLabels coarse;
  coarse.planes = {lattice.toCoarse(left), lattice.toCoarse(right)};
  coarse.labels = cv::Mat(4, 8, CV_16UC1, cv::Scalar(0));
  coarse.labels(cv::Rect(0, 0, 3, 3)).setTo(1);  // block column 3, which holds u = 12..15, given to the right wall
  coarse.labels(cv::Rect(3, 0, 5, 3)).setTo(2);
  coarse.energy = 42.0;
  coarse.labellings = 3;

  const facade::FacadeLabels fine = lattice.fineLabels(coarse, d, mask, 1.5, 0.5, false);
  ASSERT_EQ(fine.labels.size(), d.size());
  EXPECT_EQ(fine.energy, 42.0);
  EXPECT_EQ(fine.labellings, 3);
  ASSERT_EQ(fine.planes.size(), 2U);
  EXPECT_NEAR(fine.planes[0].c(), left.c(), 1e-12);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::uint16_t expected = v >= 12 ? 0 : (u == 14 && v == 2) ? 2 : u < 13 ? 1 : 2;
      ASSERT_EQ(fine.labels.at<std::uint16_t>(v, u), expected) << u << ", " << v;
    }
  // Counts and fits are those of the pixels: every labelled pixel with a disparity lies on its plane.
  ASSERT_EQ(fine.pixels.size(), 2U);
  EXPECT_EQ(fine.pixels[0], 13 * 12);
  EXPECT_EQ(fine.pixels[1], 19 * 12);
  EXPECT_EQ(fine.fits[0].count(), 13U * 12U);
  EXPECT_EQ(fine.fits[1].count(), 19U * 12U - 1U);
  Plane fitted;
  ASSERT_TRUE(fine.fits[1].solve(fitted));
  EXPECT_NEAR(fitted.a(), right.a(), 1e-9);
  EXPECT_NEAR(fitted.c(), right.c(), 1e-9);
}

TEST(SegmentationLattice, ABoundaryPixelNoPlaneExplainsGoesToTheUnlabelledSide)
{
  const Lattice lattice{2, 8, 4};
  const Plane wall(0.0, 0.0, 20.0);
  cv::Mat d(4, 8, CV_32FC1, cv::Scalar(20.0f));
  d.at<float>(1, 3) = 5.0f;  // a pole in front of the wall, at the wall's edge block
  d.at<float>(1, 1) = 5.0f;  // the same inside the wall, its blocks around all the wall's: keeps the wall's label
  const cv::Mat mask(4, 8, CV_8UC1, cv::Scalar(255));
  facade::FacadeLabels coarse;
  coarse.planes = {lattice.toCoarse(wall)};
  coarse.labels = cv::Mat(2, 4, CV_16UC1, cv::Scalar(0));
  coarse.labels.colRange(0, 2).setTo(1);
  const facade::FacadeLabels fine = lattice.fineLabels(coarse, d, mask, 1.5, 0.5, false);
  EXPECT_EQ(fine.labels.at<std::uint16_t>(1, 3), 0);
  EXPECT_EQ(fine.labels.at<std::uint16_t>(1, 2), 1);
  // Block column 0's blocks around reach column 1 only: all the wall's, so the pole pixel there keeps the label.
  EXPECT_EQ(fine.labels.at<std::uint16_t>(1, 1), 1);
  // Outside the wall's blocks, the wall's plane explains the pixels beside its edge: they join it.
  EXPECT_EQ(fine.labels.at<std::uint16_t>(0, 4), 1);
  EXPECT_EQ(fine.labels.at<std::uint16_t>(0, 5), 1);
  EXPECT_EQ(fine.labels.at<std::uint16_t>(0, 6), 0);  // two blocks away from the wall's
}

TEST(SegmentationLattice, ARemnantSmallerThanABlockGetsNoPlane)
{
  // One block of plane 2 amid plane 1, three of its four pixels on plane 1: they join plane 1, and the one left on
  // plane 2 is less than a block.
  const Lattice lattice{2, 8, 4};
  const Plane one(0.0, 0.0, 20.0), two(0.0, 0.0, 10.0);
  cv::Mat d(4, 8, CV_32FC1, cv::Scalar(20.0f));
  d.at<float>(0, 2) = 10.0f;
  const cv::Mat mask(4, 8, CV_8UC1, cv::Scalar(255));
  facade::FacadeLabels coarse;
  coarse.planes = {lattice.toCoarse(one), lattice.toCoarse(two)};
  coarse.labels = cv::Mat(2, 4, CV_16UC1, cv::Scalar(1));
  coarse.labels.at<std::uint16_t>(0, 1) = 2;
  const facade::FacadeLabels fine = lattice.fineLabels(coarse, d, mask, 1.5, 0.5, true);
  EXPECT_EQ(fine.labels.at<std::uint16_t>(0, 2), 0);
  EXPECT_EQ(cv::countNonZero(fine.labels == 1), 31);
  ASSERT_EQ(fine.pixels.size(), 2U);
  EXPECT_EQ(fine.pixels[0], 31);
  EXPECT_EQ(fine.pixels[1], 0);
}

}  // namespace
