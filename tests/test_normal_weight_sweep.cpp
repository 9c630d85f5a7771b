// The normal weight of Eq. 17, measured against PCL's plain SampleConsensusModelPlane on two facades meeting at a
// corner (the full sweep is in docs/normal_weight.md, written by bench/normal_weight_sweep).

#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "corner_sweep.h"

namespace {

using facade::test::sweepCorners;

constexpr int kSeeds = 10;

TEST(NormalWeight, KeepsNearFacadesApartWherePlainRansacMergesThem)
{
  // The regime where the weight helps: a corner whose dihedral angle is about twice its distance in metres
  // (8 m and 15-20°, 10 m and 20°, 15 m and 45°), normals on a (u, v, -100·D) cloud. There PCL's plane model takes
  // both facades as one in most runs; the weighted model in at most a third as many.
  int plain = 0, weighted = 0, runs = 0;
  const std::vector<std::pair<double, double>> regime = {{8.0, 15.0}, {8.0, 20.0}, {10.0, 20.0}, {15.0, 45.0}};
  for (const auto& [distance, dihedral] : regime)
    for (const auto& cell : sweepCorners({distance}, {dihedral}, {100.0}, kSeeds)) {
      plain += cell.plain_merged;
      weighted += cell.weighted_merged;
      runs += cell.runs;
    }
  EXPECT_GE(plain, 0.7 * runs) << "PCL's model no longer merges these facades: the regime moved";
  EXPECT_LE(3 * weighted, plain) << "plain merged " << plain << ", weighted " << weighted << " of " << runs;
}

TEST(NormalWeight, NoEffectAtDepthScaleOne)
{
  // With k = 1 a facade's disparity slope (~0.01 px/px) tilts its (u, v, -D) normal by well under a degree, so
  // |<n_m, n_local>| ≈ 1 everywhere and Eq. 17 reduces to the plain residual: same outcome as PCL's model.
  for (const auto& cell : sweepCorners({5.0, 10.0}, {10.0, 20.0}, {1.0}, kSeeds))
    EXPECT_NEAR(cell.weighted_merged, cell.plain_merged, 1) << cell.distance_m << " m, " << cell.dihedral_deg << "°";
}

TEST(NormalWeight, NoHelpForDistantFacades)
{
  // At 20-30 m disparity noise dominates the 5×5 normals: both models merge 10-20° corners alike.
  for (const auto& cell : sweepCorners({20.0, 30.0}, {10.0, 20.0}, {100.0}, kSeeds / 2)) {
    EXPECT_EQ(cell.plain_merged, cell.runs);
    EXPECT_GE(cell.weighted_merged, cell.runs - 1);
  }
}

}  // namespace
