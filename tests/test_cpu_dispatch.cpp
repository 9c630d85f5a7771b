// The AVX2 kernels (src/cpu_dispatch.h) against the SSE2 ones: the same candidates, bit for bit, on synthetic
// frames that exercise every path of the owner assignment (split halves, odd widths for the column tails) and
// RANSAC's scoring.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "cpu_dispatch.h"
#include "facade/plane_candidates.h"
#include "facade/synthetic_scene.h"

namespace {

facade::PlaneCandidates extract(const facade::SyntheticScene& scene, unsigned seed)
{
  auto options = facade::PlaneCandidateExtractor::Options::defaults(16.0);
  options.seed = seed;
  return facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
}

bool sameBits(double a, double b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expectIdentical(const facade::PlaneCandidates& sse2, const facade::PlaneCandidates& avx2, unsigned seed)
{
  ASSERT_EQ(sse2.planes.size(), avx2.planes.size()) << "seed " << seed;
  EXPECT_EQ(sse2.samples, avx2.samples) << "seed " << seed;
  for (std::size_t k = 0; k < sse2.planes.size(); ++k) {
    const auto& a = sse2.planes[k];
    const auto& b = avx2.planes[k];
    SCOPED_TRACE(testing::Message() << "seed " << seed << ", candidate " << a.id);
    EXPECT_TRUE(sameBits(a.plane.a(), b.plane.a()) && sameBits(a.plane.b(), b.plane.b()) &&
                sameBits(a.plane.c(), b.plane.c()));
    for (int i = 0; i < 9; ++i)
      EXPECT_TRUE(sameBits(a.covariance(i), b.covariance(i)));
    EXPECT_EQ(a.support.indices, b.support.indices);
    EXPECT_EQ(a.fit_left_out.indices, b.fit_left_out.indices);
    EXPECT_EQ(a.sample_inliers.indices, b.sample_inliers.indices);
  }
}

class CpuDispatch : public testing::Test
{
protected:
  void TearDown() override { facade::detail::setAvx2Enabled(true); }
};

TEST_F(CpuDispatch, Avx2AndSse2KernelsGiveTheSameCandidates)
{
  facade::detail::setAvx2Enabled(true);
  if (!facade::detail::avx2Enabled())
    GTEST_SKIP() << "no AVX2 on this CPU (or FACADE_NO_AVX2 is set): only the SSE2 kernels run";
  // Seed 14 is the benchmark frame (a split, so split halves share pixels); 1002 × 313 and 501 × 311 leave column
  // tails of 2 and 5 after the groups of 8 and 4, and odd tails on the half-resolution lattice.
  struct Frame
  {
    unsigned seed;
    int width, height;
  };
  for (const Frame frame : {Frame{14, 500, 312}, Frame{134, 500, 312}, Frame{3, 1002, 313}, Frame{7, 501, 311}}) {
    facade::SyntheticSceneGenerator::Options options;
    options.seed = frame.seed;
    options.width = frame.width;
    options.height = frame.height;
    const auto scene = facade::SyntheticSceneGenerator(options).generate();
    facade::detail::setAvx2Enabled(false);
    const auto sse2 = extract(scene, frame.seed);
    facade::detail::setAvx2Enabled(true);
    const auto avx2 = extract(scene, frame.seed);
    ASSERT_GE(sse2.planes.size(), 2u) << "seed " << frame.seed;
    expectIdentical(sse2, avx2, frame.seed);
  }
}

TEST_F(CpuDispatch, DisablingAvx2Holds)
{
  facade::detail::setAvx2Enabled(false);
  EXPECT_FALSE(facade::detail::avx2Enabled());
}

}  // namespace
