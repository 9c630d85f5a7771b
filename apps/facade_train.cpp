// facade_train: trains the BMA+D classifier (§3.4) on a dataset folder's labelled frames → one model file.

#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "app_common.h"
#include "facade/bma_classifier.h"
#include "facade/dataset.h"
#include "facade/errors.h"
#include "facade/ground_plane.h"
#include "facade/uvd_cloud.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_train: trains the BMA+D classifier (boosting on multilevel aggregates with disparity features, §2-3)\n"
    "on every frame of one or more dataset folders (each frame needs NAME_building.png), and writes the models\n"
    "to one file (docs/bma.md has the shipped models' recipe).\n"
    "usage: facade_train --dataset DIR [--dataset DIR]... [--dataset-weights W,...] --out model.yml\n"
    "                    [--variant bma+d|bma|point+haar]\n"
    "                    [--weak-count N] [--max-depth D] [--samples-per-frame N] [--working-width W] [--seed N]\n"
    "                    [--color] [--geometry] [--texture] [--balance-classes] [--image-model-on-all-pixels]\n"
    "                    [--stack [--stack-context [--image-context]]] [--label-consistency C]\n"
    "                    [--mirror-image-frames] [--threads N]";

/// "features 12/40, 31 s left" on one self-overwriting line of stderr.
class ProgressLine
{
public:
  void operator()(const std::string& stage, int done, int total)
  {
    const double elapsed = facade::app::msSince(start_) / 1000.0;
    std::fprintf(stderr, "\rfacade_train: %s %d/%d", stage.c_str(), done, total);
    if (stage == "features" && done < total)
      std::fprintf(stderr, ", about %.0f s left for the features   ", elapsed / done * (total - done));
    else
      std::fprintf(stderr, ", %.0f s                               ", elapsed);
    if (done == total)
      std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

int run(int argc, char** argv)
{
  const facade::BmaClassifier::Options defaults;
  po::options_description options("options");
  options.add_options()              //
      ("help,h", "print this help")  //
      ("dataset", po::value<std::vector<std::string>>()->required()->composing(),
       "dataset folder (docs/dataset.md); repeatable: the model trains on every frame of each")  //
      ("dataset-weights", po::value<std::string>(),
       "W1,W2,...: one per --dataset, in order: each frame of that dataset draws W times --samples-per-frame "
       "(e.g. more for a few real stereo frames beside many synthetic ones; default 1 each)")  //
      ("out", po::value<std::string>()->required(), "model file to write (YAML)")              //
      ("seed", po::value<unsigned>()->default_value(defaults.seed), "pixel sampling seed")     //
      ("threads", po::value<int>()->default_value(0), "OpenCV threads for training (0: OpenCV's choice)");
  facade::app::addTrainingOptions(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm, facade::app::OutputKind::kFile))
    return facade::app::kOk;

  facade::BmaClassifier::Options train_options = facade::app::trainingOptions(vm);
  train_options.seed = vm["seed"].as<unsigned>();
  if (vm["threads"].as<int>() > 0)
    cv::setNumThreads(vm["threads"].as<int>());

  std::vector<facade::Dataset> datasets;
  for (const std::string& folder : vm["dataset"].as<std::vector<std::string>>()) {
    datasets.push_back(facade::Dataset::load(folder));
    datasets.back().requireBuildingLabels();
  }
  std::vector<double> weights(datasets.size(), 1.0);
  if (vm.count("dataset-weights")) {
    const std::string text = vm["dataset-weights"].as<std::string>();
    const std::vector<double> given = facade::app::numberList("--dataset-weights", text);
    for (const double w : given)
      if (!(w > 0.0))
        throw facade::app::UsageError("--dataset-weights '" + text + "': weights must be positive");
    if (given.size() != datasets.size())
      throw facade::app::UsageError("--dataset-weights '" + text + "': " + std::to_string(given.size()) +
                                    " weights for " + std::to_string(datasets.size()) + " --dataset folders");
    weights = given;
  }
  std::vector<facade::BmaTrainingFrame> frames;
  for (std::size_t d = 0; d < datasets.size(); ++d)
    for (std::size_t i = 0; i < datasets[d].frames.size(); ++i) {
      const facade::Dataset& dataset = datasets[d];
      facade::DatasetFrame frame = dataset.readFrame(i, train_options.features.color);
      // The geometric features need the camera and the ground of every frame with a disparity.
      std::optional<facade::SceneGeometry> geometry;
      if (dataset.calibration && facade::countValidDisparities(frame.disparity_px) > 0)
        geometry = facade::estimateSceneGeometry(frame.disparity_px, *dataset.calibration);
      else if (train_options.features.geometry && facade::countValidDisparities(frame.disparity_px) > 0)
        throw facade::InputError(dataset.folder + ": --geometry needs a calibrated dataset (frame " + frame.name + ")");
      frames.push_back(
          {frame.image, frame.disparity_px, frame.building, dataset.frames[i].image, geometry, weights[d]});
    }
  ProgressLine progress;
  facade::BmaTrainingStats stats;
  const facade::BmaClassifier classifier = facade::BmaClassifier::train(
      frames, train_options, &stats,
      [&](const std::string& stage, int done, int total) { progress(stage, done, total); });
  classifier.save(vm["out"].as<std::string>());

  std::cerr << "facade_train: " << stats.frames << " frames; suitable pixels " << stats.suitable_disparity_px
            << " with valid disparity, " << stats.suitable_image_px << " without; trained on "
            << stats.samples_disparity << " + " << stats.samples_image << " samples; features "
            << static_cast<int>(stats.features_ms / 1000.0) << " s, boosting "
            << static_cast<int>(stats.training_ms / 1000.0) << " s → " << vm["out"].as<std::string>() << "\n";
  for (const bool disparity_model : {true, false}) {
    const std::vector<std::string> used = classifier.usedFeatures(disparity_model);
    std::cerr << "  " << (disparity_model ? "image + disparity" : "image-only") << " model: " << used.size()
              << " features used:";
    for (std::size_t i = 0; i < used.size() && i < 12; ++i)
      std::cerr << ' ' << used[i];
    std::cerr << (used.size() > 12 ? " ...\n" : "\n");
  }
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_train", [&] { return run(argc, argv); });
}
