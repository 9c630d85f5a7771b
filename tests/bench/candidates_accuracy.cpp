// Accuracy of the candidate planes on seeded synthetic scenes, per preset and per setting that `default` changes
// (docs/plane_candidates.md). Usage: candidates_accuracy [first seed, default 101] [scenes, default 30]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "candidate_matching.h"

namespace {

using Options = facade::PlaneCandidateExtractor::Options;

struct Row
{
  std::string name;
  Options options;
};

struct Tally
{
  int near = 0, near_2deg = 0, near_3sigma = 0, far = 0, far_3sigma = 0, far_2deg = 0;
  std::vector<double> near_angles;
  double ms = 0.0;
  int planes = 0;
};

}  // namespace

int main(int argc, char** argv)
{
  const unsigned first = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 101;
  const int scenes = argc > 2 ? std::atoi(argv[2]) : 30;
  const auto variant = [](const std::string& name, const std::function<void(Options&)>& change) {
    Options o = Options::defaults(16.0);
    change(o);
    return Row{name, o};
  };
  const std::vector<Row> rows = {
      {"paper", Options::paper(16.0)},
      {"default", Options::defaults(16.0)},
      variant("default, depth_scale 1", [](Options& o) { o.depth_scale = 1.0; }),
      variant("default, threshold σ_η = 5 raw (0.31 px)",
              [](Options& o) { o.sigma_px = 5.0 / 16.0, o.threshold_sigmas = 1.0; }),
      variant("default, 80 % clustered, 12 planes",
              [](Options& o) { o.ransac.clustered_fraction = 0.8, o.ransac.max_planes = 12; }),
      variant("default, no local-mean gate", [](Options& o) { o.refit.smoothing_px = 0; }),
      variant("default, one round", [](Options& o) { o.sampling.rounds = 1; }),
      variant("default, no split", [](Options& o) { o.split.enabled = false; }),
      variant("default, no resplit", [](Options& o) { o.split.resplit = false; }),
      variant("default, resplit of every candidate", [](Options& o) { o.split.resplit_max_tilt_deg = 90.0; }),
      variant("default, no refit", [](Options& o) { o.refit.enabled = false; }),
  };
  std::vector<facade::SyntheticScene> cache;
  for (unsigned seed = first; seed < first + static_cast<unsigned>(scenes); ++seed) {
    facade::SyntheticSceneGenerator::Options so;
    so.seed = seed;
    cache.push_back(facade::SyntheticSceneGenerator(so).generate());
  }
  std::printf(
      "Seeds %u-%u (%d noisy scenes, 500×312). Facades whose valid-disparity pixels cover >= 2 %% of the frame; near = "
      "within 15 m.\n\n",
      first, first + scenes - 1, scenes);
  std::printf(
      "| setting | near within 2° | near median / 90th pct angle | near within 3σ | far within 3σ | far within 2° | "
      "candidates per frame | ms per frame |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& row : rows) {
    Tally t;
    for (std::size_t s = 0; s < cache.size(); ++s) {
      const auto& scene = cache[s];
      Options options = row.options;
      options.seed = first + static_cast<unsigned>(s);
      const auto start = std::chrono::steady_clock::now();
      const auto found = facade::PlaneCandidateExtractor(options).extract(scene.disparity, scene.calibration);
      t.ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      t.planes += static_cast<int>(found.planes.size());
      for (const auto& truth : scene.facades) {
        if (facade::test::observedPixels(scene, truth) < 0.02 * static_cast<double>(scene.disparity.total()))
          continue;
        const double best = facade::test::bestAngleDeg(found, truth, scene.calibration);
        const bool within_3sigma =
            facade::test::sigmasFromTruth(facade::test::owningCandidate(found, scene, truth), truth) <= 3.0;
        if (truth.distance_m <= 15.0) {
          ++t.near;
          t.near_2deg += best < 2.0;
          t.near_3sigma += within_3sigma;
          t.near_angles.push_back(best);
          continue;
        }
        ++t.far;
        t.far_2deg += best < 2.0;
        t.far_3sigma += within_3sigma;
      }
    }
    std::sort(t.near_angles.begin(), t.near_angles.end());
    const auto pct = [&](double q) {
      return t.near_angles.empty() ? NAN : t.near_angles[static_cast<std::size_t>(q * (t.near_angles.size() - 1))];
    };
    std::printf("| %s | %d/%d | %.2f° / %.2f° | %d/%d | %d/%d | %d/%d | %.1f | %.1f |\n", row.name.c_str(), t.near_2deg,
                t.near, pct(0.5), pct(0.9), t.near_3sigma, t.near, t.far_3sigma, t.far, t.far_2deg, t.far,
                static_cast<double>(t.planes) / scenes, t.ms / scenes);
    std::fflush(stdout);
  }
  return 0;
}
