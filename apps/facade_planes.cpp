// facade_planes: candidate facade planes of one frame (§4.2) → planes.json, timing.json, cloud.pcd,
// cloud_metric.pcd (when calibrated).

#include <chrono>
#include <iostream>

#include "app_common.h"
#include "facade/errors.h"
#include "facade/io.h"
#include "facade/overlay.h"
#include "facade/pcd_writer.h"
#include "facade/plane_candidates.h"
#include "facade/uvd_cloud.h"
#include "output_set.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_planes: candidate facade planes of a stereo frame (iterated RANSAC with local normals, §4.2).\n"
    "usage: facade_planes --disparity D.png | --image L.png --right R.png [--disparity-scale S] [--invalid V]\n"
    "                     [--calib f,B,cx,cy] [--preset paper|default] [--seed N] --out DIR\n"
    "writes DIR/planes.json, DIR/timing.json, DIR/cloud.pcd (u, v, -D labelled by candidate), with --calib\n"
    "DIR/cloud_metric.pcd, and with --image DIR/overlay.png (each candidate's pixels coloured over the image)";

int run(int argc, char** argv)
{
  po::options_description options("options");
  options.add_options()                                                                                      //
      ("help,h", "print this help")                                                                          //
      ("disparity", po::value<std::string>(), "disparity map (8/16-bit PNG or PGM)")                         //
      ("image", po::value<std::string>(), "left image: overlay.png; with --right, disparity by StereoSGBM")  //
      ("right", po::value<std::string>(), "right image, rectified with the left")                            //
      ("preset", po::value<std::string>()->default_value("default"), "paper | default")                      //
      ("seed", po::value<unsigned>()->default_value(1), "random seed (sampling and RANSAC)")                 //
      ("out", po::value<std::string>()->required(), "output folder");
  facade::app::addDisparityEncodingOptions(options);
  facade::app::addCalibrationOption(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm))
    return facade::app::kOk;
  // Begun before any input is read: a folder that cannot take the set is refused at once, and whatever fails later
  // leaves the previous set as it was.
  const std::string out = vm["out"].as<std::string>();
  facade::app::OutputSet outputs(out);

  const facade::app::FrameSettings settings = facade::app::frameSettings(vm);
  const facade::DisparityEncoding& encoding = settings.encoding;
  const auto calibration = settings.calibration();
  const std::string preset = vm["preset"].as<std::string>();
  const unsigned seed = vm["seed"].as<unsigned>();
  facade::PlaneCandidateExtractor::Options extractor_options;
  try {
    extractor_options = facade::PlaneCandidateExtractor::Options::preset(preset, encoding.disparity_scale);
  } catch (const facade::InputError& e) {
    throw facade::app::UsageError(std::string("--preset: ") + e.what());
  }
  extractor_options.seed = seed;

  // timing.json: "read" (the input files), "rectify" / "stereo" (from a pair), the extraction's stages, "write"
  // (the outputs), "total" (processing: inputs in memory to results in memory).
  std::vector<std::pair<std::string, double>> loading;  // rectify, stereo
  const auto read_start = std::chrono::steady_clock::now();
  cv::Mat image;  // the left image, with --image
  const cv::Mat disparity = facade::app::loadDisparity(facade::app::frameFiles(vm), settings, &loading, &image);
  const facade::app::InputTiming input = facade::app::inputTiming(facade::app::msSince(read_start), loading);
  std::vector<std::pair<std::string, double>> timing = input.stages;

  const auto start = std::chrono::steady_clock::now();
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(
      facade::uvdCloudFromDisparity(disparity, extractor_options.depth_scale));
  timing.emplace_back("lift", facade::app::msSince(start));
  const auto candidates = facade::PlaneCandidateExtractor(extractor_options).extract(cloud, calibration);
  timing.emplace_back("sample", candidates.sample_ms);
  timing.emplace_back("normals", candidates.normals_ms);
  timing.emplace_back("ransac", candidates.ransac_ms);
  timing.emplace_back("refit", candidates.refit_ms);
  const double processing_ms = input.processing_ms + facade::app::msSince(start);

  const auto write_start = std::chrono::steady_clock::now();

  facade::PlanesDocument document = facade::app::planesDocument(
      candidates, disparity.size(), encoding, extractor_options.depth_scale, preset, seed, calibration);
  facade::writePlanesJson(outputs.path("planes.json"), document);
  const cv::Mat labels = facade::supportLabels(candidates);
  facade::writePcd(outputs.path("cloud.pcd"), *cloud, labels);
  if (calibration)
    facade::writePcd(outputs.path("cloud_metric.pcd"), facade::metricCloudFromDisparity(disparity, *calibration),
                     labels);
  if (!image.empty())
    facade::writePng(outputs.path("overlay.png"), facade::renderLabelOverlay(image, labels));
  timing.emplace_back("write", facade::app::msSince(write_start));
  timing.emplace_back("total", processing_ms);
  facade::writeTimingJson(outputs.path("timing.json"), timing);
  outputs.commit();

  std::cerr << "facade_planes: " << candidates.planes.size()
            << " candidate plane(s), stop: " << facade::toString(candidates.stop) << ", "
            << candidates.clustered_samples << "/" << candidates.usable_samples << " usable samples clustered → " << out
            << "/planes.json\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_planes", [&] { return run(argc, argv); });
}
