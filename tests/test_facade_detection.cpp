// Issue 3's acceptance figures on synthetic scenes with a noisy ground-truth P(building), `default` preset; the
// same figures for `paper` and for each setting are in docs/facade_labeling.md (bench/detection_accuracy).

#include <cstdio>

#include <gtest/gtest.h>

#include "detection_scoring.h"

namespace {

TEST(FacadeDetection, DefaultMeetsTheIssueFiguresOnHeldOutScenes)
{
  // Seeds 101-124: `default` was chosen on seeds 1-30.
  constexpr unsigned kFirst = 101;
  constexpr int kScenes = 24;
  facade::ConfusionMatrix mrf, thresholded;
  int scored = 0, detected = 0, labels = 0;
  long clutter = 0, clutter_labelled = 0, clutter_in_mask = 0;
  for (unsigned seed = kFirst; seed < kFirst + kScenes; ++seed) {
    facade::SyntheticSceneGenerator::Options so;
    so.seed = seed;
    const auto scene = facade::SyntheticSceneGenerator(so).generate();
    facade::ProbabilityNoise noise;
    noise.seed = seed;
    const cv::Mat probability = facade::noisyBuildingProbability(scene.building, noise);
    auto options = facade::FacadeSegmenter::Options::defaults(16.0);
    options.candidates.seed = seed;
    const auto result = facade::FacadeSegmenter(options).segment(scene.disparity, probability, scene.calibration);
    mrf.add(result.building, scene.building);
    thresholded.add(facade::test::thresholdProbability(probability), scene.building);
    for (const auto& f : facade::test::scoreFacades(result, scene)) {
      // Scored: facades whose pixels with valid disparity cover >= 2 % of the frame (the rule of test_gold_planes;
      // far facades the matcher barely sees have no plane to find — docs/facade_labeling.md counts them too).
      if (f.observed_share < 0.02)
        continue;
      ++scored;
      const bool ok = f.detected && f.largest_angle_deg <= 3.0;
      detected += ok;
      labels += f.labels;
      std::printf("seed %u facade %d: %.1f %% of the frame, covered %.0f %%, %d label(s), largest %.0f %% at %.2f°%s\n",
                  seed, f.id, 100.0 * f.frame_share, 100.0 * f.covered, f.labels, 100.0 * f.largest_share,
                  f.largest_angle_deg, ok ? "" : "  <- missed");
    }
    const auto c = facade::test::scoreClutter(result, scene);
    clutter += c.in_front, clutter_labelled += c.labelled, clutter_in_mask += c.mask_building;
  }
  std::printf("mask F %.3f (thresholded %.3f); detected within 3°: %d/%d; labels per facade %.2f; clutter in front "
              "of facades labelled: %ld/%ld px (the mask calls %ld of them building)\n",
              mrf.fScore(), thresholded.fScore(), detected, scored, static_cast<double>(labels) / scored,
              clutter_labelled, clutter, clutter_in_mask);
  EXPECT_GT(mrf.fScore(), thresholded.fScore());
  ASSERT_GT(scored, 20);
  EXPECT_GE(detected, 0.95 * scored);
  // A tree in front of a facade stays label 0: under `default` only pixels the mask calls building take a plane
  // (the high level adds none), and the mask's own errors there — from P's smooth noise field — stay small.
  EXPECT_LE(clutter_labelled, clutter_in_mask);
  EXPECT_LT(clutter_labelled, 0.08 * clutter);
}

}  // namespace
