// Why far facades miss the 3σ test (docs/plane_candidates.md, "What is not met yet"): for each scored facade beyond
// 15 m, the candidate that owns most of it, what its support holds, where the facade's in-band pixels went, and how
// far from the exact plane two refits of the same candidate land:
//   clean  - the candidate's support without the pixels of other surfaces (what a perfect split would give);
//   oracle - every valid pixel of the facade within the threshold of the plane, refitted to the fixed point with
//            the ground-truth facade ids (what a perfect support selection would give).
// Both use the band factor of the covariance, as the candidates do.
// Usage: far_facades [first seed, default 301] [scenes, default 100]

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <vector>

#include "candidate_matching.h"
#include "facade/plane_fit.h"

namespace {

struct Refit
{
  facade::Plane plane;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

/// Mahalanobis distance of \p truth's exact plane from \p fit (+inf when the fit failed).
double sigmas(const Refit& fit, const facade::SyntheticFacade& truth)
{
  if (!fit.covariance.allFinite())
    return std::numeric_limits<double>::infinity();
  return std::sqrt(facade::mahalanobisSquared(fit.plane, fit.covariance, truth.disparity_plane));
}

/// The least-squares plane of \p pixels with the band-limited covariance of a support selected at \p band_px.
Refit solve(const facade::PlaneFit& pixels, double band_px)
{
  Refit out;
  double rms = 0.0;
  if (!pixels.solve(out.plane, out.covariance, rms))
    out.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
  else
    out.covariance *= facade::bandLimitedCovarianceFactor(rms, band_px);
  return out;
}

}  // namespace

int main(int argc, char** argv)
{
  const unsigned first = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 301;
  const int scenes = argc > 2 ? std::atoi(argv[2]) : 100;
  int far = 0, within = 0, clean_within = 0, oracle_within = 0;
  std::printf("Seeds %u-%u, default preset, far facades (> 15 m, valid-disparity pixels >= 2 %% of the frame).\n\n",
              first, first + static_cast<unsigned>(scenes) - 1);
  std::printf(
      "| seed | facade | distance m | observed px | owner | σ | angle ° | owner's support by surface | "
      "in band: owner / other / none | clean σ | oracle σ |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (unsigned seed = first; seed < first + static_cast<unsigned>(scenes); ++seed) {
    const auto scene = facade::test::noisyScene(seed);
    const auto found = facade::test::defaultCandidates(scene, seed);
    const double band = found.threshold_px;
    const int width = scene.disparity.cols;
    const float* disparity = scene.disparity.ptr<float>();
    const auto* ids = scene.facade_ids.ptr<std::uint16_t>();
    std::vector<int> holder(scene.disparity.total(), -1);  // candidate index of each supported pixel
    for (std::size_t k = 0; k < found.planes.size(); ++k)
      for (const auto i : found.planes[k].support.indices)
        holder[static_cast<std::size_t>(i)] = static_cast<int>(k);
    for (const auto& truth : scene.facades) {
      const int observed = facade::test::observedPixels(scene, truth);
      if (truth.distance_m <= 15.0 || observed < 0.02 * static_cast<double>(scene.disparity.total()))
        continue;
      ++far;
      const facade::PlaneCandidate* owner = facade::test::owningCandidate(found, scene, truth);
      const double sigma = facade::test::sigmasFromTruth(owner, truth);
      within += sigma <= 3.0;
      std::printf("| %u | %d | %.1f | %d | ", seed, truth.id, truth.distance_m, observed);
      if (!owner) {
        std::printf("none | inf | | | | | |\n");
        continue;
      }
      const int owner_index = static_cast<int>(owner - found.planes.data());
      std::map<int, int> by_surface;  // facade id (0: not a facade) -> pixels
      facade::PlaneFit clean;
      for (const auto i : owner->support.indices) {
        ++by_surface[ids[i]];
        if (ids[i] == truth.id)
          clean.add(i % width, i / width, disparity[i]);
      }
      int own = 0, other = 0, none = 0;
      for (std::size_t i = 0; i < scene.disparity.total(); ++i) {
        if (ids[i] != truth.id || !std::isfinite(disparity[i]) ||
            std::abs(owner->plane.residualPx(static_cast<double>(i % width), static_cast<double>(i / width),
                                             disparity[i])) >= band)
          continue;
        own += holder[i] == owner_index, other += holder[i] >= 0 && holder[i] != owner_index, none += holder[i] < 0;
      }
      Refit oracle{owner->plane, owner->covariance};
      for (int iteration = 0; iteration < 20; ++iteration) {
        facade::PlaneFit in_band;
        for (std::size_t i = 0; i < scene.disparity.total(); ++i) {
          const double u = static_cast<double>(i % width), v = static_cast<double>(i / width);
          if (ids[i] == truth.id && std::isfinite(disparity[i]) &&
              std::abs(oracle.plane.residualPx(u, v, disparity[i])) < band)
            in_band.add(u, v, disparity[i]);
        }
        const Refit next = solve(in_band, band);
        if (!next.covariance.allFinite())
          break;
        oracle = next;
      }
      const double clean_sigma = sigmas(solve(clean, band), truth), oracle_sigma = sigmas(oracle, truth);
      clean_within += clean_sigma <= 3.0;
      oracle_within += oracle_sigma <= 3.0;
      std::printf("%d | %.2f | %.2f |", owner->id, sigma,
                  facade::dihedralAngleDeg(owner->plane.metric(scene.calibration).normal, truth.metric.normal));
      for (const auto& [id, count] : by_surface)
        std::printf(" %s%d: %d", id == 0 ? "other " : "facade ", id, count);
      std::printf(" | %d / %d / %d | %.2f | %.2f |\n", own, other, none, clean_sigma, oracle_sigma);
    }
  }
  std::printf("\nWithin 3σ: %d/%d as found, %d/%d clean, %d/%d oracle.\n", within, far, clean_within, far,
              oracle_within, far);
  return 0;
}
