// Building masks and facade segmentations of FacadeSegmenter on seeded synthetic scenes with a noisy P(building),
// per preset and per setting that `default` changes (docs/facade_labeling.md).
// Usage: detection_accuracy [first seed, default 101] [scenes, default 30] [noisy|sgbm, default noisy] [model.yml]
// With a model file, P(building) is that BMA+D classifier's instead (the whole chain, as facade_detect runs it).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "facade/bma_classifier.h"

#include "detection_scoring.h"

namespace {

using Options = facade::FacadeSegmenter::Options;

struct Row
{
  std::string name;
  Options options;
};

struct Frame
{
  facade::SyntheticScene scene;
  cv::Mat probability;
};

}  // namespace

int main(int argc, char** argv)
{
  const unsigned first = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 101;
  const int scenes = argc > 2 ? std::atoi(argv[2]) : 30;
  const bool sgbm = argc > 3 && std::string(argv[3]) == "sgbm";
  const std::string model_path = argc > 4 ? argv[4] : "";
  std::optional<facade::BmaClassifier> classifier;
  if (!model_path.empty())
    classifier = facade::BmaClassifier::load(model_path);
  const auto variant = [](const std::string& name, const std::function<void(Options&)>& change) {
    Options o = Options::defaults(16.0);
    change(o);
    return Row{name, o};
  };
  std::vector<Row> rows = {
      {"paper", Options::paper(16.0)},
      {"default", Options::defaults(16.0)},
      variant("default, γ_m = 10 (paper)", [](Options& o) { o.labeler.gamma_mid = 10.0; }),
      variant("default, γ_m = 0.5", [](Options& o) { o.labeler.gamma_mid = 0.5; }),
      variant("default, γ_m = 2", [](Options& o) { o.labeler.gamma_mid = 2.0; }),
      variant("default, γ_h = 1 (paper)", [](Options& o) { o.labeler.gamma_high = 1.0; }),
      variant("default, γ_h = 0.1", [](Options& o) { o.labeler.gamma_high = 0.1; }),
      variant("default, γ_h = 0.2", [](Options& o) { o.labeler.gamma_high = 0.2; }),
      variant("default, D_max = frame maximum", [](Options& o) { o.labeler.max_disparity_quantile = 1.0; }),
      variant("default, planes on background too",
              [](Options& o) {
                o.labeler.planes_on_building_only = false;
                o.labeler.fill_invalid_regions = false;  // needs the background fixed
                o.labeler.enclosed_holes_only = false;   // a mode of the fill
              }),
      variant("default, invalid pixels in the MRF (paper)",
              [](Options& o) {
                o.labeler.fill_invalid_regions = false;
                o.labeler.enclosed_holes_only = false;
              }),
      variant("default, no refit", [](Options& o) { o.labeler.refit_iterations = 0; }),
      variant("default, one label-and-refit round", [](Options& o) { o.labeler.refit_iterations = 1; }),
      variant("default, converged before the refit", [](Options& o) { o.labeler.cycles_before_refit = 0; }),
      variant("default, unused planes kept", [](Options& o) { o.labeler.drop_unused_planes = false; }),
      variant("default, plane label cost 20", [](Options& o) { o.labeler.plane_label_cost = 20.0; }),
      variant("default, coplanar facades not merged", [](Options& o) { o.merge_coplanar = false; }),
      variant("default, merge: pieces within 10°", [](Options& o) { o.merge_max_angle_deg = 10.0; }),
      variant("default, merge: union within 10° of the larger", [](Options& o) { o.merge_max_turn_deg = 10.0; }),
      variant("default, merge cost at most 10× the noise", [](Options& o) { o.merge_max_extra_rms = 10.0; }),
      variant("default, merge tested on the pixels, not 16-px blocks", [](Options& o) { o.merge_block_px = 1; }),
      variant("default, merge on the pixels, 1.5× the noise, union within 10°",
              [](Options& o) {
                o.merge_block_px = 1;
                o.merge_max_extra_rms = 1.5;
                o.merge_max_turn_deg = 10.0;
              }),
      variant("default, creases not split", [](Options& o) { o.split_creases = false; }),
      variant("default, no split, the merge's earlier bounds (10×, union within 15°)",
              [](Options& o) {
                o.split_creases = false;
                o.merge_max_extra_rms = 10.0;
                o.merge_max_turn_deg = 15.0;
              }),
      variant("default, split at F ≥ 20", [](Options& o) { o.split_min_f = 20.0; }),
      variant("default, no verticality prior", [](Options& o) { o.max_facade_tilt_deg = 90.0; }),
      variant("default, every hole takes a border label", [](Options& o) { o.labeler.enclosed_holes_only = false; }),
      variant("default, residual scale D_max (paper)", [](Options& o) { o.labeler.plane_residual_scale_px = 0.0; }),
      variant("default, γ not scaled with the width", [](Options& o) { o.labeler.smoothness_reference_width_px = 0; }),
      variant("default, paper's candidates",
              [](Options& o) { o.candidates = facade::PlaneCandidateExtractor::Options::paper(16.0); }),
  };
  // DETECTION_ROWS=a;b;...: only the rows whose name is one of these (e.g. "paper;default").
  if (const char* only = std::getenv("DETECTION_ROWS")) {
    const std::string wanted = std::string(";") + only + ";";
    rows.erase(std::remove_if(rows.begin(), rows.end(),
                              [&](const Row& r) { return wanted.find(";" + r.name + ";") == std::string::npos; }),
               rows.end());
  }

  std::vector<Frame> frames;
  for (unsigned seed = first; seed < first + static_cast<unsigned>(scenes); ++seed) {
    facade::SyntheticSceneGenerator::Options so;
    so.seed = seed;
    so.mode = sgbm ? facade::SyntheticSceneGenerator::Mode::Sgbm : facade::SyntheticSceneGenerator::Mode::Noisy;
    Frame frame;
    frame.scene = facade::SyntheticSceneGenerator(so).generate();
    facade::ProbabilityNoise noise;
    noise.seed = seed;
    frame.probability = classifier ? classifier->predict(frame.scene.left, frame.scene.disparity)
                                   : facade::noisyBuildingProbability(frame.scene.building, noise);
    frames.push_back(std::move(frame));
  }

  facade::ConfusionMatrix thresholded;
  for (const auto& frame : frames)
    thresholded.add(facade::test::thresholdProbability(frame.probability), frame.scene.building);
  std::printf(
      "Seeds %u-%u (%d %s scenes, 500×312), P(building) from %s.\n"
      "Thresholded P > 0.5: building F = %.3f. Facades scored: their pixels with valid disparity cover >= 2 %% "
      "of the frame.\n\n",
      first, first + scenes - 1, scenes, sgbm ? "SGBM" : "noisy",
      classifier ? ("the BMA+D classifier " + model_path).c_str() : "noisyBuildingProbability (seed = scene seed)",
      thresholded.fScore());
  std::printf(
      "| setting | mask F | detected (>= 5 %% covered) | detected, largest segment within 3° | largest segment "
      "median angle | labels per facade | all facades >= 2 %% of the frame: detected within 3° | clutter in front "
      "labelled | ms per frame (MRF) |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& row : rows) {
    facade::ConfusionMatrix mask;
    int scored = 0, detected = 0, within = 0, labels = 0, all = 0, all_within = 0;
    long clutter = 0, clutter_labelled = 0;
    std::vector<double> angles;
    double mrf_ms = 0.0, total_ms = 0.0;
    facade::FacadeSegmenter segmenter;  // one for the row's frames, as a robot keeps one for its stream
    for (std::size_t i = 0; i < frames.size(); ++i) {
      Options options = row.options;
      options.candidates.seed = first + static_cast<unsigned>(i);
      segmenter.setOptions(options);
      const auto start = std::chrono::steady_clock::now();
      const facade::FacadeSegmentation result =
          segmenter.segment(frames[i].scene.disparity, frames[i].probability, frames[i].scene.calibration);
      total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      for (const auto& [stage, ms] : result.timing_ms)
        if (stage == "mid_level" || stage == "high_level")
          mrf_ms += ms;
      mask.add(result.building, frames[i].scene.building);
      for (const auto& f : facade::test::scoreFacades(result, frames[i].scene)) {
        if (f.frame_share >= 0.02) {
          ++all;
          all_within += f.detected && f.largest_angle_deg <= 3.0;
        }
        if (f.observed_share < 0.02)
          continue;
        ++scored;
        detected += f.detected;
        within += f.detected && f.largest_angle_deg <= 3.0;
        labels += f.labels;
        if (f.detected)
          angles.push_back(f.largest_angle_deg);
      }
      const auto c = facade::test::scoreClutter(result, frames[i].scene);
      clutter += c.in_front, clutter_labelled += c.labelled;
    }
    std::sort(angles.begin(), angles.end());
    const double median = angles.empty() ? 90.0 : angles[angles.size() / 2];
    std::printf("| %s | %.3f | %d/%d | %d/%d | %.2f° | %.2f | %d/%d | %.1f %% | %.0f (%.0f) |\n", row.name.c_str(),
                mask.fScore(), detected, scored, within, scored, median,
                scored ? static_cast<double>(labels) / scored : 0.0, all_within, all,
                clutter ? 100.0 * static_cast<double>(clutter_labelled) / static_cast<double>(clutter) : 0.0,
                total_ms / frames.size(), mrf_ms / frames.size());
    std::fflush(stdout);
  }
  return 0;
}
