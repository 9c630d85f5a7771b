// Gold-standard planes: candidate planes against the exact planes of seeded synthetic scenes (noisy mode),
// `default` preset. Seeds 101-130 were not used to choose the preset (it was tuned on seeds 1-30).

#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "candidate_matching.h"

namespace {

constexpr unsigned kFirstSeed = 101;
constexpr int kScenes = 30;
constexpr double kNearM = 15.0;
constexpr double kMinCoverage = 0.02;

struct Outcome
{
  int near = 0, near_within_2deg = 0, near_within_3sigma = 0, far = 0, far_within_3sigma = 0;
};

TEST(GoldPlanes, DefaultPresetRecoversTheExactPlanes)
{
  Outcome outcome;
  for (unsigned seed = kFirstSeed; seed < kFirstSeed + kScenes; ++seed) {
    const auto scene = facade::test::noisyScene(seed);
    const auto found = facade::test::defaultCandidates(scene, seed);
    const double frame = static_cast<double>(scene.disparity.total());
    for (const auto& truth : scene.facades) {
      // Coverage counts the facade's pixels with a valid disparity: a facade the stereo camera does not see (seed 125
      // has one wholly inside the matcher's left band) cannot have a candidate.
      if (facade::test::observedPixels(scene, truth) < kMinCoverage * frame)
        continue;
      const double best_angle = facade::test::bestAngleDeg(found, truth, scene.calibration);
      if (truth.distance_m <= kNearM) {
        ++outcome.near;
        outcome.near_within_2deg += best_angle < 2.0 ? 1 : 0;
        const facade::PlaneCandidate* owner = facade::test::owningCandidate(found, scene, truth);
        outcome.near_within_3sigma += facade::test::sigmasFromTruth(owner, truth) <= 3.0 ? 1 : 0;
        if (best_angle >= 2.0)
          std::printf("seed %u facade %d (%.1f m, %d px): best candidate %.2f° off\n", seed, truth.id, truth.distance_m,
                      truth.pixels, best_angle);
        continue;
      }
      // Far: the candidate that supports most of the facade's pixels, judged by its own fit covariance.
      const facade::PlaneCandidate* owner = facade::test::owningCandidate(found, scene, truth);
      const double sigmas = facade::test::sigmasFromTruth(owner, truth);
      ++outcome.far;
      outcome.far_within_3sigma += sigmas <= 3.0 ? 1 : 0;
      std::printf("seed %u far facade %d (%.1f m, %d px): owner %d, %.1f σ, best angle %.2f°\n", seed, truth.id,
                  truth.distance_m, truth.pixels, owner ? owner->id : 0, sigmas, best_angle);
    }
  }
  std::printf("near facades within 2°: %d/%d, within 3σ: %d/%d; far facades within 3σ: %d/%d\n",
              outcome.near_within_2deg, outcome.near, outcome.near_within_3sigma, outcome.near,
              outcome.far_within_3sigma, outcome.far);
  ASSERT_GE(outcome.near, 30);
  // Every near facade (46/46 on these seeds, docs/plane_candidates.md).
  EXPECT_EQ(outcome.near_within_2deg, outcome.near);
  // The covariance describes the spread: with unbiased planes about 97 % of facades are within 3σ (χ² with 3
  // degrees of freedom below 9). Measured 44/46 here (42/46 before the final fit left out the crossing strips).
  EXPECT_GE(outcome.near_within_3sigma, outcome.near - 3);
  // Every far facade (3/3 on these seeds). On the 100-scene sets 301-400 and 131-230 it is 12/16 and 18/20: far
  // facades remain the open problem of this stage (docs/plane_candidates.md; build/bench/far_facades lists them).
  EXPECT_EQ(outcome.far_within_3sigma, outcome.far);
}

// Seed 312 (of the larger held-out set 301-400) has a facade at 25.8 m whose candidate was 3.5σ off its exact plane
// while it kept the full threshold as its gate: a merge with a candidate of a few dozen pixels had given the union
// the small one's gate, and the next pass let other candidates, by priority, take in-band pixels of the facade.
// The union now keeps the gate of its larger part (measured: 2.2σ, a support of 5997 px against 5109). The rule
// itself is test_candidate_set's (CandidateSet.AppendSplitMergeCompactKeepTheIndices); this keeps the accuracy.
TEST(GoldPlanes, AFarFacadeStaysWithin3SigmaAfterAMerge)
{
  const auto scene = facade::test::noisyScene(312);
  const auto found = facade::test::defaultCandidates(scene, 312);
  ASSERT_GE(scene.facades.size(), 2u);
  const auto& truth = scene.facades[1];
  ASSERT_GT(truth.distance_m, 25.0);
  const facade::PlaneCandidate* owner = facade::test::owningCandidate(found, scene, truth);
  ASSERT_NE(owner, nullptr);
  std::size_t on_facade = 0;
  for (const auto i : owner->support.indices)
    on_facade += scene.facade_ids.ptr<std::uint16_t>()[i] == truth.id ? 1 : 0;
  const double sigmas = facade::test::sigmasFromTruth(owner, truth);
  std::printf("facade %d (%.1f m): owner %d, %zu px of it in the support, %.2f σ\n", truth.id, truth.distance_m,
              owner->id, on_facade, sigmas);
  EXPECT_LE(sigmas, 3.0);
}

// Where another candidate's plane comes close to a facade's, which of the two takes a pixel depends on the pixel's
// noise, so what the facade keeps of that strip tilts its fit; the final fit leaves such strips out. Seed 134
// (131-230) has a facade at 20.0 m whose neighbour's candidate, first in priority, took a line of pixels where the
// two planes cross (4.6σ off its exact plane before, 0.4σ after); seed 167 one at 26.1 m (3.3σ before, 0.6σ after).
TEST(GoldPlanes, TheFinalFitLeavesOutCrossingStrips)
{
  for (const auto& [seed, id] : {std::pair{134u, 3}, std::pair{167u, 2}}) {
    const auto scene = facade::test::noisyScene(seed);
    const auto found = facade::test::defaultCandidates(scene, seed);
    const facade::SyntheticFacade* truth = nullptr;
    for (const auto& f : scene.facades)
      truth = f.id == id ? &f : truth;
    ASSERT_NE(truth, nullptr);
    ASSERT_GT(truth->distance_m, 15.0);
    const facade::PlaneCandidate* owner = facade::test::owningCandidate(found, scene, *truth);
    ASSERT_NE(owner, nullptr);
    const double sigmas = facade::test::sigmasFromTruth(owner, *truth);
    std::printf("seed %u facade %d (%.1f m): owner %d, %zu px of support, %.2f σ\n", seed, id, truth->distance_m,
                owner->id, owner->support.indices.size(), sigmas);
    EXPECT_LE(sigmas, 2.0) << "seed " << seed;
  }
}

// A candidate can grow over a facade and the one beside it, joined at their corner, in the passes after the split
// step; resplit (in `default`) tests every near-vertical candidate once more. Seed 738 (fresh, 701-800): without it
// one candidate holds facade 1 at 12.5 m and facade 2 at 24.9 m, its best column cut F = 614 at the end, its plane
// 5.8° from vertical, and facade 1's best candidate is 13° off; seed 582 (501-600): facade 3 at 28.5 m shares a
// candidate with facade 4 and is 69σ off its exact plane.
TEST(GoldPlanes, AResplitSeparatesACandidateThatGrewOverTwoFacades)
{
  for (const auto& [seed, id] : {std::pair{738u, 1}, std::pair{582u, 3}}) {
    const auto scene = facade::test::noisyScene(seed);
    const facade::SyntheticFacade* truth = nullptr;
    for (const auto& f : scene.facades)
      truth = f.id == id ? &f : truth;
    ASSERT_NE(truth, nullptr);
    auto options = facade::PlaneCandidateExtractor::Options::defaults(16.0);
    options.seed = seed;
    ASSERT_TRUE(options.split.resplit);
    const auto with = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
    options.split.resplit = false;
    const auto without = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
    const double sigmas_without =
        facade::test::sigmasFromTruth(facade::test::owningCandidate(without, scene, *truth), *truth);
    const double sigmas_with =
        facade::test::sigmasFromTruth(facade::test::owningCandidate(with, scene, *truth), *truth);
    const double angle_without = facade::test::bestAngleDeg(without, *truth, scene.calibration),
                 angle_with = facade::test::bestAngleDeg(with, *truth, scene.calibration);
    std::printf(
        "seed %u facade %d (%.1f m): %zu candidates, %.2f° and %.2f σ without resplit; %zu, %.2f° and %.2f σ with it\n",
        seed, id, truth->distance_m, without.planes.size(), angle_without, sigmas_without, with.planes.size(),
        angle_with, sigmas_with);
    EXPECT_GT(angle_without, 5.0) << "seed " << seed;
    EXPECT_GT(sigmas_without, 10.0) << "seed " << seed;
    if (truth->distance_m <= 15.0)
      EXPECT_LT(angle_with, 2.0) << "seed " << seed;
    else
      EXPECT_LE(sigmas_with, 3.0) << "seed " << seed;
  }
}

bool samePlanes(const facade::PlaneCandidates& a, const facade::PlaneCandidates& b)
{
  if (a.planes.size() != b.planes.size())
    return false;
  for (std::size_t k = 0; k < a.planes.size(); ++k)
    if (a.planes[k].plane.coefficients() != b.planes[k].plane.coefficients() ||
        a.planes[k].support.indices != b.planes[k].support.indices)
      return false;
  return true;
}

// The second test is for near-vertical candidates only. On the benchmark frame (seed 14, extractor seed 1) a
// tilted candidate with F = 59.5 at its best cut, 30° from vertical, would be split, at 24 % more instructions:
// `default` leaves it alone and gives the candidates it gives without resplit. Without a calibration, which
// verticality needs, every candidate is tested. That the vertical test alone keeps a tilted compound candidate
// whole is test_candidate_refit's (Refitter.TheVerticalTestLeavesATiltedPairAlone).
TEST(GoldPlanes, TheResplitLeavesTiltedCandidatesAlone)
{
  const auto scene = facade::test::noisyScene(14);
  auto options = facade::PlaneCandidateExtractor::Options::defaults(16.0);
  const auto gated = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
  const auto uncalibrated = facade::PlaneCandidateExtractor(options).extract(scene.disparity);
  options.split.resplit = false;
  const auto without = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
  options.split.resplit = true;
  options.split.resplit_max_tilt_deg = 90.0;
  const auto every = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
  std::printf("seed 14: %zu candidates without resplit, %zu with it, %zu testing every candidate, %zu uncalibrated\n",
              without.planes.size(), gated.planes.size(), every.planes.size(), uncalibrated.planes.size());
  EXPECT_TRUE(samePlanes(gated, without));
  EXPECT_TRUE(samePlanes(uncalibrated, every));
}

}  // namespace
