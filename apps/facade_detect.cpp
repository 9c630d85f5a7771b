// facade_detect: the main job. One frame (image + disparity, or a rectified pair) → P(building), building mask,
// facade segmentation and the plane of each facade (§4), with every output of docs/design.md.

#include <chrono>
#include <iostream>
#include <optional>

#include <opencv2/core.hpp>
#include "app_common.h"
#include "facade/bma_classifier.h"
#include "facade/errors.h"
#include "facade/facade_segmenter.h"
#include "facade/io.h"
#include "facade/overlay.h"
#include "facade/pcd_io.h"
#include "facade/uvd_cloud.h"
#include "output_set.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_detect: building mask, facade segmentation and facade planes of a stereo frame (§4).\n"
    "usage: facade_detect --image I.png (--disparity D.png | --right R.png) [--disparity-scale S] [--invalid V]\n"
    "                     [--calib f,B,cx,cy] [--probability P.png | --model M.yml] [--preset SPEC]\n"
    "                     [--up x,y,z] [--seed N] --out DIR\n"
    "writes DIR/building.png (255 = building), facades.png (16-bit, k = facade k), probability.png, planes.json,\n"
    "timing.json, overlay.png (facades coloured over the image), cloud.pcd (u, v, -D labelled by facade) and, with\n"
    "--calib, cloud_metric.pcd. P(building) comes from the BMA+D classifier (--model, else the shipped model) or\n"
    "from P.png: 8-bit (p = v/255) or 16-bit (p = v/65535).";

facade::PlanesDocument planesDocument(const facade::FacadeSegmentation& result, const cv::Size& size,
                                      const facade::DisparityEncoding& encoding, double depth_scale,
                                      const std::string& preset, unsigned seed,
                                      const std::optional<facade::StereoCalibration>& calibration)
{
  facade::PlanesDocument document = facade::app::planesHeader(size, encoding, depth_scale, preset, seed, calibration);
  for (const auto& facade : result.planes) {
    facade::PlaneRecord record;
    static_cast<facade::PlaneEstimate&>(record) = facade;
    record.id = facade.id;
    record.inliers = static_cast<int>(facade.inliers);
    record.pixels = static_cast<int>(facade.indices.indices.size());
    document.planes.push_back(record);
  }
  return document;
}

int run(int argc, char** argv)
{
  po::options_description options("options");
  options.add_options()                                                                                           //
      ("help,h", "print this help")                                                                               //
      ("image", po::value<std::string>()->required(), "left image (gray or colour)")                              //
      ("disparity", po::value<std::string>(), "disparity map (8/16-bit PNG or PGM)")                              //
      ("right", po::value<std::string>(), "right image, rectified with the left: disparity by SGBM")              //
      ("probability", po::value<std::string>(), "P(building) map, 8- or 16-bit PNG, the image's size")            //
      ("model", po::value<std::string>(), "BMA+D classifier model from facade_train (default: the shipped one)")  //
      ("preset", po::value<std::string>()->default_value("default"),
       "paper | default | a preset with fields changed, e.g. 'default{grow_facades=1}' (keys: "
       "FacadeSegmenter::Options::set)")                                                      //
      ("seed", po::value<unsigned>()->default_value(1), "random seed (sampling and RANSAC)")  //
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

  if (vm.count("probability") && vm.count("model"))
    throw facade::app::UsageError("give at most one of --probability and --model");
  const facade::DisparityEncoding encoding = facade::app::disparityEncoding(vm);
  const auto calibration = facade::app::calibration(vm);
  const auto up = facade::app::up(vm);
  if (up && !calibration)
    throw facade::app::UsageError("--up needs --calib: the up direction is metric");
  const std::string preset = vm["preset"].as<std::string>();
  const unsigned seed = vm["seed"].as<unsigned>();
  facade::FacadeSegmenter::Options segmenter_options;
  try {
    segmenter_options = facade::FacadeSegmenter::Options::fromSpec(preset, encoding.disparity_scale);
  } catch (const facade::InputError& e) {
    throw facade::app::UsageError(std::string("--preset: ") + e.what());
  }
  segmenter_options.candidates.seed = seed;

  std::vector<std::pair<std::string, double>> timing;
  cv::Mat image;
  const cv::Mat disparity = facade::app::loadDisparity(vm, encoding, &timing, &image);
  // P(building): the given map, or the BMA+D classifier's (--model, else the shipped model).
  cv::Mat probability;
  std::optional<facade::app::LoadedClassifier> classifier;
  if (vm.count("probability")) {
    const std::string probability_path = vm["probability"].as<std::string>();
    probability = facade::readProbabilityMap(probability_path);
    facade::requireSize(probability, disparity.size(), probability_path, "the disparity map");
  } else {
    classifier = facade::app::loadClassifier(vm, image, timing);
  }

  const auto start = std::chrono::steady_clock::now();
  facade::FacadeSegmenter segmenter(segmenter_options);
  const facade::FacadeSegmentation result =
      classifier ? segmenter.segment(classifier->image, disparity, classifier->classifier, calibration, up)
                 : segmenter.segment(disparity, probability, calibration, up);
  timing.insert(timing.end(), result.timing_ms.begin(), result.timing_ms.end() - 1);  // all but "total"

  const double depth_scale = segmenter_options.candidates.depth_scale;
  facade::writePng(outputs.path("building.png"), result.building);
  facade::writePng(outputs.path("facades.png"), result.facades);
  facade::writeProbabilityMap(outputs.path("probability.png"), result.probability);
  facade::writePlanesJson(outputs.path("planes.json"),
                          planesDocument(result, disparity.size(), encoding, depth_scale, preset, seed, calibration));
  facade::writePng(outputs.path("overlay.png"), facade::renderLabelOverlay(image, result.facades));
  facade::writePcd(outputs.path("cloud.pcd"),
                   facade::labelledCloud(facade::uvdCloudFromDisparity(disparity, depth_scale), result.facades));
  if (calibration)
    facade::writePcd(outputs.path("cloud_metric.pcd"),
                     facade::labelledCloud(facade::metricCloudFromDisparity(disparity, *calibration), result.facades));
  timing.emplace_back("total", facade::app::msSince(start));
  facade::writeTimingJson(outputs.path("timing.json"), timing);
  outputs.commit();

  int building_px = cv::countNonZero(result.building);
  std::cerr << "facade_detect: " << result.planes.size() << " facade(s) from " << result.candidates.planes.size()
            << " candidate plane(s), " << building_px << " building pixels → " << out << "/overlay.png, " << out
            << "/planes.json\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_detect", [&] { return run(argc, argv); });
}
