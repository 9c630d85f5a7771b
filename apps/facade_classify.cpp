// facade_classify: P(building) per pixel of one frame by the BMA+D classifier (§3) → probability.png.

#include <chrono>
#include <iostream>
#include <string>

#include "app_common.h"
#include "facade/aggregation.h"
#include "facade/bma_classifier.h"
#include "facade/errors.h"
#include "facade/ground_plane.h"
#include "facade/io.h"
#include "output_set.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_classify: P(building) per pixel of a stereo frame by the BMA+D classifier (§2-3).\n"
    "usage: facade_classify --image L.png (--disparity D.png | --right R.png) [--disparity-scale S] [--invalid V]\n"
    "                       [--calib f,B,cx,cy | FILE [--up x,y,z]] [--model M.yml] [--classify-level K] [--levels]\n"
    "                       --out DIR\n"
    "writes DIR/probability.png (8-bit, p = v/255) and DIR/timing.json; with --levels also the aggregate levels of\n"
    "both hierarchies, at the classifier's working width, as DIR/intensity_levelK.png and DIR/disparity_levelK.png\n"
    "(random gray per aggregate, like the paper's Fig. 3). Without --model, the shipped model is used.";

int run(int argc, char** argv)
{
  po::options_description options("options");
  options.add_options()                                                                                 //
      ("help,h", "print this help")                                                                     //
      ("image", po::value<std::string>()->required(), "left image")                                     //
      ("disparity", po::value<std::string>(), "disparity map (8/16-bit PNG or PGM)")                    //
      ("right", po::value<std::string>(), "right image, rectified with the left")                       //
      ("model", po::value<std::string>(), "model file from facade_train (default: the shipped model)")  //
      ("classify-level", po::value<int>()->default_value(0),
       "score once per aggregate of this intensity level, at its member nearest the centroid (0: every pixel)")  //
      ("levels", "also write the aggregate levels as images")                                                    //
      ("out", po::value<std::string>()->required(), "output folder");
  facade::app::addDisparityEncodingOptions(options);
  facade::app::addCalibrationOption(options);
  facade::app::addUpOption(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm))
    return facade::app::kOk;
  // Begun before any input is read: a folder that cannot take the set is refused at once, and whatever fails later
  // leaves the previous set as it was.
  const std::string out = vm["out"].as<std::string>();
  facade::app::OutputSet outputs(out);

  const facade::app::FrameFiles files = facade::app::frameFiles(vm);
  const facade::app::FrameSettings settings = facade::app::frameSettings(vm);
  const auto calibration = settings.calibration();
  const auto& up = files.up;
  if (up && !calibration)
    throw facade::app::UsageError("--up needs --calib: the up direction is metric");
  // timing.json: "read" (the input files), "rectify" / "stereo" (from a pair), "load_model", the classifier's
  // stages, "write" (the outputs), "total" (processing: inputs in memory to results in memory).
  std::vector<std::pair<std::string, double>> loading;  // rectify, stereo, load_model
  const auto read_start = std::chrono::steady_clock::now();
  cv::Mat image, image_color;
  const cv::Mat disparity = facade::app::loadDisparity(files, settings, &loading, &image, &image_color);
  facade::app::Classifiers classifiers(settings);
  const facade::app::FrameClassifier loaded = classifiers.forFrame(files, image, loading, image_color);
  const facade::app::InputTiming input = facade::app::inputTiming(facade::app::msSince(read_start), loading);
  std::vector<std::pair<std::string, double>> timing = input.stages;
  double processing_ms = input.processing_ms;
  const facade::BmaClassifier& classifier = *loaded.classifier;
  image = loaded.image;

  // A model with geometric features needs the camera and the ground.
  if (classifier.needsGeometry() && !calibration)
    throw facade::InputError(loaded.path + ": the model has geometric features (height, tilt) and needs --calib");
  std::optional<facade::SceneGeometry> geometry;
  if (calibration) {
    const auto start = std::chrono::steady_clock::now();
    geometry = facade::estimateSceneGeometry(disparity, *calibration, up);
    timing.emplace_back("ground", facade::app::msSince(start));
    processing_ms += timing.back().second;
  }
  facade::BmaTimings t;
  const int classify_level = vm["classify-level"].as<int>();
  if (classify_level < 0)
    throw facade::app::UsageError("--classify-level must be 0 or more (got " + std::to_string(classify_level) + ")");
  const cv::Mat probability = classifier.predict(image, disparity, geometry, &t, classify_level);
  timing.emplace_back("resize", t.resize_ms);
  timing.emplace_back("coarsening", t.coarsening_ms);
  timing.emplace_back("features", t.features_ms);
  timing.emplace_back("prediction", t.prediction_ms);
  timing.emplace_back("classify", t.total_ms);
  processing_ms += t.total_ms;
  const auto write_start = std::chrono::steady_clock::now();
  facade::writeProbabilityMap(outputs.path("probability.png"), probability);
  if (vm.count("levels")) {
    cv::Mat working_image, working_disparity;
    facade::BmaClassifier::toWorkingResolution(classifier.options().working_width_px, image, disparity, working_image,
                                               working_disparity);
    const facade::BmaFrame frame = classifier.features().prepare(working_image, working_disparity);
    facade::writeLevelImages(frame.intensityHierarchy(), outputs.path("intensity"));
    facade::writeLevelImages(frame.disparityHierarchy(), outputs.path("disparity"));
  }
  timing.emplace_back("write", facade::app::msSince(write_start));
  timing.emplace_back("total", processing_ms);
  facade::writeTimingJson(outputs.path("timing.json"), timing);
  outputs.commit();
  std::cerr << "facade_classify: " << image.cols << "x" << image.rows << " classified in "
            << static_cast<int>(t.total_ms + 0.5) << " ms → " << out << "/probability.png\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_classify", [&] { return run(argc, argv); });
}
