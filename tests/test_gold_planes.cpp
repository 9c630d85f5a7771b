// Gold-standard planes: candidate planes against the exact planes of seeded synthetic scenes (noisy mode),
// `default` preset. Seeds 101-130 were not used to choose the preset (it was tuned on seeds 1-30).

#include <cmath>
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
  int near = 0, near_within_2deg = 0, far = 0, far_within_3sigma = 0;
};

TEST(GoldPlanes, DefaultPresetRecoversTheExactPlanes)
{
  Outcome outcome;
  for (unsigned seed = kFirstSeed; seed < kFirstSeed + kScenes; ++seed) {
    facade::SyntheticSceneGenerator::Options scene_options;
    scene_options.seed = seed;
    const auto scene = facade::SyntheticSceneGenerator(scene_options).generate();
    auto options = facade::PlaneCandidateExtractor::Options::defaults(16.0);
    options.seed = seed;
    const auto found = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
    const double frame = static_cast<double>(scene.disparity.total());
    for (const auto& truth : scene.facades) {
      // Coverage counts the facade's pixels with a valid disparity: a facade the stereo camera does not see (seed 125
      // has one wholly inside the matcher's left band) cannot have a candidate.
      if (facade::test::observedPixels(scene, truth) < kMinCoverage * frame)
        continue;
      const double best_angle = facade::test::bestAngleDeg(found, truth);
      if (truth.distance_m <= kNearM) {
        ++outcome.near;
        outcome.near_within_2deg += best_angle < 2.0 ? 1 : 0;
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
  std::printf("near facades within 2°: %d/%d; far facades within 3σ: %d/%d\n", outcome.near_within_2deg, outcome.near,
              outcome.far_within_3sigma, outcome.far);
  ASSERT_GE(outcome.near, 30);
  // Every near facade (46/46 on these seeds, docs/plane_candidates.md).
  EXPECT_EQ(outcome.near_within_2deg, outcome.near);
  // Every far facade (3/3 on these seeds). On the larger held-out set 301-400 it is 10/16: far facades remain the
  // open problem of this stage (docs/plane_candidates.md).
  EXPECT_EQ(outcome.far_within_3sigma, outcome.far);
}

}  // namespace
