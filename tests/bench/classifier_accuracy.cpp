// classifier_accuracy: the paper's Table 1 on synthetic data — trains point + Haar boosting, appearance-only BMA
// and BMA+D on one dataset folder and scores them pixel-wise on another (docs/bma.md).
//
// usage: classifier_accuracy TRAIN_DIR TEST_DIR [weak_count] [samples_per_frame] [variants]
//   variants: comma-separated subset of point+haar,bma,bma+d (default all three)

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "facade/bma_classifier.h"
#include "facade/dataset.h"

#include "pixel_scores.h"

namespace {

using facade::bench::kCalibrationBins;
using facade::bench::Scores;

std::vector<std::string> split(const std::string& list)
{
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc < 3) {
    std::fprintf(stderr, "usage: classifier_accuracy TRAIN_DIR TEST_DIR [weak_count] [samples_per_frame] [variants]\n");
    return 1;
  }
  const facade::Dataset train = facade::Dataset::load(argv[1]);
  const facade::Dataset test = facade::Dataset::load(argv[2]);
  train.requireBuildingLabels();
  test.requireBuildingLabels();
  facade::BmaClassifier::Options options;
  if (argc > 3)
    options.weak_count = std::atoi(argv[3]);
  if (argc > 4)
    options.samples_per_frame = std::atoi(argv[4]);
  const std::vector<std::string> variants = split(argc > 5 ? argv[5] : "point+haar,bma,bma+d");

  std::vector<facade::BmaTrainingFrame> frames;
  for (std::size_t i = 0; i < train.frames.size(); ++i) {
    const facade::DatasetFrame f = train.readFrame(i);
    frames.push_back({f.image, f.disparity_px, f.building, f.name, std::nullopt});
  }
  std::vector<facade::DatasetFrame> held_out;
  for (std::size_t i = 0; i < test.frames.size(); ++i)
    held_out.push_back(test.readFrame(i));

  std::printf(
      "training: %s (%zu frames), testing: %s (%zu frames), %d weak learners, %d samples per frame and model\n\n",
      argv[1], frames.size(), argv[2], held_out.size(), options.weak_count, options.samples_per_frame);
  std::printf(
      "| classifier | BG→BG | BG→Bldg | Bldg→BG | Bldg→Bldg | building F | accuracy | AUC | train s | "
      "predict ms/frame | features used |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::pair<std::string, Scores>> calibration;
  for (const std::string& name : variants) {
    options.variant = facade::variantFromString(name);
    facade::BmaTrainingStats stats;
    cv::setNumThreads(-1);
    const facade::BmaClassifier classifier = facade::BmaClassifier::train(frames, options, &stats);
    cv::setNumThreads(1);  // prediction single-threaded, as the benchmarks are
    Scores all, valid, invalid;
    for (const facade::DatasetFrame& f : held_out) {
      facade::BmaTimings t;
      const cv::Mat p = classifier.predict(f.image, f.disparity_px, std::nullopt, &t);
      const cv::Mat has_disparity = f.disparity_px == f.disparity_px;  // NaN compares unequal
      all.add(p, f.building, cv::Mat());
      valid.add(p, f.building, has_disparity);
      invalid.add(p, f.building, has_disparity == 0);
      all.predict_ms += t.total_ms;
      ++all.frames;
    }
    const std::size_t used =
        classifier.usedFeatures(true).size() +
        (options.variant == facade::BmaClassifier::Variant::BmaD ? classifier.usedFeatures(false).size() : 0);
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.4f | %.4f | %.4f | %.0f | %.0f | %zu |\n", name.c_str(),
                all.confusion.backgroundRatePercent(), 100.0 - all.confusion.backgroundRatePercent(),
                100.0 - all.confusion.buildingRatePercent(), all.confusion.buildingRatePercent(),
                all.confusion.fScore(), all.confusion.accuracy(), all.roc.auc(),
                (stats.training_ms + stats.features_ms) / 1000.0, all.predict_ms / all.frames, used);
    std::fprintf(stderr, "%s: valid-disparity pixels F %.4f acc %.4f; invalid F %.4f acc %.4f; samples %d + %d\n",
                 name.c_str(), valid.confusion.fScore(), valid.confusion.accuracy(), invalid.confusion.fScore(),
                 invalid.confusion.accuracy(), stats.samples_disparity, stats.samples_image);
    calibration.emplace_back(name, all);
  }
  std::printf(
      "\nCalibration on the held-out pixels (P bin: mean P / observed building fraction / pixels):\n\n| P bin |");
  for (const auto& [name, s] : calibration)
    std::printf(" %s |", name.c_str());
  std::printf("\n|---|");
  for (std::size_t i = 0; i < calibration.size(); ++i)
    std::printf("---|");
  std::printf("\n");
  for (int b = 0; b < kCalibrationBins; ++b) {
    std::printf("| %.1f-%.1f |", b / 10.0, (b + 1) / 10.0);
    for (const auto& [name, s] : calibration)
      if (s.count[b] > 0)
        std::printf(" %.3f / %.3f / %.0f |", s.p_sum[b] / s.count[b], s.positives[b] / s.count[b], s.count[b]);
      else
        std::printf(" - |");
    std::printf("\n");
  }
  return 0;
}
