// kitti_classifier: leave-one-out smoke test of the three classifiers on the KITTI 2015 frames in
// ../shared/data/kitti2015 (disparity from StereoMatcher, labels from the building masks): for each frame, train
// on the other two and score it. Three frames support no ranking; the tables show that training and prediction run
// on real 1242×375 frames and what they give (docs/bma.md).
//
// usage: kitti_classifier [KITTI_DIR] [weak_count] [samples_per_frame]

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "facade/bma_classifier.h"
#include "facade/io.h"
#include "facade/stereo.h"

#include "pixel_scores.h"

int main(int argc, char** argv)
{
  const std::string dir = argc > 1 ? argv[1] : std::string(FACADE_SHARED_DATA_DIR) + "/kitti2015";
  if (!std::filesystem::exists(dir + "/000000_10_left_gray.png")) {
    std::fprintf(stderr, "kitti_classifier: %s has no KITTI frames: skipped\n", dir.c_str());
    return 0;
  }
  facade::BmaClassifier::Options options;
  options.weak_count = argc > 2 ? std::atoi(argv[2]) : 100;
  options.samples_per_frame = argc > 3 ? std::atoi(argv[3]) : 5000;
  std::vector<facade::BmaTrainingFrame> frames;
  for (const char* name : {"000000_10", "000001_10", "000002_10"}) {
    const std::string prefix = dir + "/" + name;
    const cv::Mat left = facade::readGrayImage(prefix + "_left_gray.png");
    const cv::Mat right = facade::readGrayImage(prefix + "_right_gray.png");
    frames.push_back(
        {left, facade::StereoMatcher().compute(left, right), facade::readMask(prefix + "_building_mask.png"), name,
         std::nullopt});
  }
  std::printf("KITTI 2015 leave-one-out, %d weak learners, %d samples per frame and model, features at %d px width\n\n",
              options.weak_count, options.samples_per_frame, options.working_width_px);
  std::printf(
      "| held-out frame | classifier | BG→BG | BG→Bldg | Bldg→BG | Bldg→Bldg | building F | accuracy | AUC |\n"
      "|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (std::size_t held = 0; held < frames.size(); ++held) {
    std::vector<facade::BmaTrainingFrame> training;
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (i != held)
        training.push_back(frames[i]);
    for (const auto variant : {facade::BmaClassifier::Variant::PointHaar, facade::BmaClassifier::Variant::Bma,
                               facade::BmaClassifier::Variant::BmaD}) {
      options.variant = variant;
      facade::bench::Scores s;
      try {
        cv::setNumThreads(-1);
        const facade::BmaClassifier classifier = facade::BmaClassifier::train(training, options);
        cv::setNumThreads(1);
        s.add(classifier.predict(frames[held].image, frames[held].disparity_px), frames[held].building, cv::Mat());
      } catch (const std::exception& e) {
        std::printf("| %s | %s | %s |\n", frames[held].name.c_str(), facade::toString(variant).c_str(), e.what());
        continue;
      }
      std::printf("| %s | %s | %.2f | %.2f | %.2f | %.2f | %.4f | %.4f | %.4f |\n", frames[held].name.c_str(),
                  facade::toString(variant).c_str(), s.confusion.backgroundRatePercent(),
                  100.0 - s.confusion.backgroundRatePercent(), 100.0 - s.confusion.buildingRatePercent(),
                  s.confusion.buildingRatePercent(), s.confusion.fScore(), s.confusion.accuracy(), s.roc.auc());
      std::fflush(stdout);
    }
  }
  return 0;
}
