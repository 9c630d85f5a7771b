#pragma once
// Matching candidate planes to the exact facades of a synthetic scene: shared by test_gold_planes and
// bench/candidates_accuracy so that the test asserts what the doc reports.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "facade/plane_candidates.h"
#include "facade/synthetic_scene.h"

namespace facade::test {

/// The noisy-mode synthetic scene of \p seed (500×312, the generator's defaults).
inline SyntheticScene noisyScene(unsigned seed)
{
  SyntheticSceneGenerator::Options options;
  options.seed = seed;
  return SyntheticSceneGenerator(options).generate();
}

/// The `default` preset's candidates of \p scene, with \p seed as the extractor's seed (as every accuracy tool runs
/// them: each scene with its own seed).
inline PlaneCandidates defaultCandidates(const SyntheticScene& scene, unsigned seed)
{
  auto options = PlaneCandidateExtractor::Options::defaults(16.0);
  options.seed = seed;
  return PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
}

/// Pixels of \p truth that have a valid disparity: what a disparity-only method can see of it (a facade behind
/// the matcher's left band, or occluded, can cover the image and still have none).
inline int observedPixels(const SyntheticScene& scene, const SyntheticFacade& truth)
{
  int observed = 0;
  for (int v = 0; v < scene.disparity.rows; ++v)
    for (int u = 0; u < scene.disparity.cols; ++u)
      observed +=
          scene.facade_ids.at<std::uint16_t>(v, u) == truth.id && std::isfinite(scene.disparity.at<float>(v, u));
  return observed;
}

/// The smallest metric normal angle between \p truth and any candidate (90° when there is none).
inline double bestAngleDeg(const PlaneCandidates& found, const SyntheticFacade& truth,
                           const StereoCalibration& calibration)
{
  double best = 90.0;
  for (const auto& c : found.planes)
    best = std::min(best, dihedralAngleDeg(c.plane.metric(calibration).normal, truth.metric.normal));
  return best;
}

/// The candidate whose support holds most of \p truth's pixels, or null.
inline const PlaneCandidate* owningCandidate(const PlaneCandidates& found, const SyntheticScene& scene,
                                             const SyntheticFacade& truth)
{
  const PlaneCandidate* owner = nullptr;
  std::size_t most = 0;
  for (const auto& c : found.planes) {
    std::size_t on_facade = 0;
    for (const auto i : c.support.indices)
      on_facade += scene.facade_ids.ptr<std::uint16_t>()[i] == truth.id ? 1 : 0;
    if (on_facade > most) {
      most = on_facade;
      owner = &c;
    }
  }
  return owner;
}

/// How many standard deviations of \p candidate's own fit covariance separate it from \p truth's exact plane
/// (the Mahalanobis distance of (a', b', c')); +inf without a candidate.
inline double sigmasFromTruth(const PlaneCandidate* candidate, const SyntheticFacade& truth)
{
  if (!candidate)
    return std::numeric_limits<double>::infinity();
  return std::sqrt(mahalanobisSquared(candidate->plane, candidate->covariance, truth.disparity_plane));
}

}  // namespace facade::test
