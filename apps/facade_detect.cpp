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
#include "facade/facade_sequence.h"
#include "facade/io.h"
#include "facade/overlay.h"
#include "facade/pcd_writer.h"
#include "facade/uvd_cloud.h"
#include "frame_list.h"
#include "output_set.h"
#include "sequence.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_detect: building mask, facade segmentation and facade planes of a stereo frame (§4).\n"
    "usage: facade_detect --image I.png (--disparity D.png | --right R.png) [--disparity-scale S] [--invalid V]\n"
    "                     [--calib f,B,cx,cy] [--probability P.png | --model M.yml] [--preset SPEC]\n"
    "                     [--up x,y,z] [--seed N] --out DIR\n"
    "       facade_detect --frames (DATASET_DIR | LIST.txt | -) [the same options but the frame's] --out DIR\n"
    "writes DIR/building.png (255 = building), facades.png (16-bit, k = facade k), probability.png, planes.json,\n"
    "timing.json, overlay.png (facades coloured over the image), cloud.pcd (u, v, -D labelled by facade) and, with\n"
    "--calib, cloud_metric.pcd. P(building) comes from the BMA+D classifier (--model, else the shipped model) or\n"
    "from P.png: 8-bit (p = v/255) or 16-bit (p = v/65535).\n"
    "With --frames, each frame's outputs go to DIR/NAME/ as one frame's would, and DIR/summary.json holds every\n"
    "frame's stage times; LIST has one frame a line, 'NAME key=path ...' (keys image, disparity, right,\n"
    "probability, up; paths relative to LIST; blank lines and # comments skipped); - reads the lines from\n"
    "standard input as they come. A frame that fails is reported and the others still run (docs/design.md).";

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

/// What every frame of a run shares.
struct Job
{
  facade::app::FrameSettings settings;
  std::string preset;
  unsigned seed = 1;
  double depth_scale = 1.0;
};

/// One frame's outcome, for the message and the summary.
struct FrameOutcome
{
  std::vector<std::pair<std::string, double>> timing;
  std::size_t facades = 0;
  std::size_t candidates = 0;
  int building_px = 0;
  std::vector<int> facade_ids;  ///< the track of each facade (facade k: facade_ids[k - 1])
};

/// Reads the frame of \p files, segments it and writes every output into \p outputs (not committed). timing.json:
/// "read" (decoding the input files), "rectify" / "stereo" (from a pair), "load_model" (when a model file is read),
/// the segmenter's stages, "write" (the outputs), "total" (processing: rectification, stereo and segmentation,
/// inputs in memory to results in memory).
FrameOutcome detectFrame(const facade::app::FrameFiles& files, const Job& job, facade::FacadeSequence& sequence,
                         facade::app::Classifiers& classifiers, facade::app::OutputSet& outputs)
{
  const auto calibration = job.settings.calibration();
  if (files.up && !calibration)
    throw facade::app::UsageError("--up needs --calib: the up direction is metric");
  if (!files.probability.empty() && !job.settings.model.empty())
    throw facade::app::UsageError("give at most one of --probability and --model");
  FrameOutcome outcome;
  std::vector<std::pair<std::string, double>> loading;  // rectify, stereo, load_model: timed by the loaders
  const auto read_start = std::chrono::steady_clock::now();
  cv::Mat image, image_color;
  const cv::Mat disparity = facade::app::loadDisparity(files, job.settings, &loading, &image, &image_color);
  // P(building): the given map, or the BMA+D classifier's (--model, else the shipped model).
  cv::Mat probability;
  std::optional<facade::app::FrameClassifier> classifier;
  if (!files.probability.empty()) {
    probability = facade::readProbabilityMap(files.probability);
    facade::requireSize(probability, disparity.size(), files.probability, "the disparity map");
  } else {
    classifier = classifiers.forFrame(files, image, loading, image_color);
  }
  const facade::app::InputTiming input = facade::app::inputTiming(facade::app::msSince(read_start), loading);
  outcome.timing = input.stages;

  const facade::FacadeSequence::Frame frame =
      classifier ? sequence.process(classifier->image, disparity, *classifier->classifier, calibration, files.up)
                 : sequence.process(disparity, probability, calibration, files.up);
  const facade::FacadeSegmentation& result = frame.segmentation;
  outcome.facade_ids = frame.facade_ids;
  outcome.timing.insert(outcome.timing.end(), result.timing_ms.begin(), result.timing_ms.end() - 1);  // not "total"
  const double processing_ms = input.processing_ms + result.timing_ms.back().second;

  const auto write_start = std::chrono::steady_clock::now();
  facade::writePng(outputs.path("building.png"), result.building);
  facade::writePng(outputs.path("facades.png"), result.facades);
  facade::writeProbabilityMap(outputs.path("probability.png"), result.probability);
  facade::writePlanesJson(outputs.path("planes.json"),
                          planesDocument(result, disparity.size(), job.settings.encoding, job.depth_scale, job.preset,
                                         job.seed, calibration));
  facade::writePng(outputs.path("overlay.png"), facade::renderLabelOverlay(image, result.facades));
  facade::writePcd(outputs.path("cloud.pcd"), facade::uvdCloudFromDisparity(disparity, job.depth_scale),
                   result.facades);
  if (calibration)
    facade::writePcd(outputs.path("cloud_metric.pcd"), facade::metricCloudFromDisparity(disparity, *calibration),
                     result.facades);
  outcome.timing.emplace_back("write", facade::app::msSince(write_start));
  outcome.timing.emplace_back("total", processing_ms);
  facade::writeTimingJson(outputs.path("timing.json"), outcome.timing);
  outcome.facades = result.planes.size();
  outcome.candidates = result.candidates.planes.size();
  outcome.building_px = cv::countNonZero(result.building);
  return outcome;
}

/// A sequence: every frame of \p list into OUT/NAME/ (each its own output set), OUT/summary.json last.
int runSequence(const std::string& out, facade::app::FrameList& list, const Job& job, facade::FacadeSequence& facades)
{
  facade::app::Sequence sequence(out, "facade_detect", list.size());
  facade::app::Classifiers classifiers(job.settings);
  while (std::optional<facade::app::ListedFrame> frame = list.next())
    sequence.run(*frame, [&](facade::app::OutputSet& outputs) {
      const FrameOutcome outcome = detectFrame(frame->files, job, facades, classifiers, outputs);
      facade::app::FrameRecord record;
      record.timing = outcome.timing;
      record.facade_ids = outcome.facade_ids;
      record.message = std::to_string(outcome.facades) + " facade(s)";
      return record;
    });
  return sequence.finish();
}

int run(int argc, char** argv)
{
  po::options_description options("options");
  options.add_options()                                                                                 //
      ("help,h", "print this help")                                                                     //
      ("image", po::value<std::string>(), "left image (gray or colour)")                                //
      ("disparity", po::value<std::string>(), "disparity map (8/16-bit PNG or PGM)")                    //
      ("right", po::value<std::string>(), "right image, rectified with the left: disparity by SGBM")    //
      ("probability", po::value<std::string>(), "P(building) map, 8- or 16-bit PNG, the image's size")  //
      ("frames", po::value<std::string>(),
       "a sequence instead of one frame: a dataset folder, a list file (NAME key=path ..., keys image, disparity, "
       "right, probability, up) or - for standard input; each frame into OUT/NAME/, OUT/summary.json last")       //
      ("model", po::value<std::string>(), "BMA+D classifier model from facade_train (default: the shipped one)")  //
      ("preset", po::value<std::string>()->default_value("default"),
       "paper | default | a preset with fields changed, e.g. 'default{grow_facades=1}', or "
       "'default{lattice_step=2}' for the MRF stages on 2x2 blocks, 3x faster (keys: "
       "FacadeSegmenter::Options::set)")  //
      ("seed", po::value<unsigned>()->default_value(1), "random seed (sampling and RANSAC)")  //
      ("out", po::value<std::string>()->required(), "output folder");
  facade::app::addDisparityEncodingOptions(options);
  facade::app::addCalibrationOption(options);
  facade::app::addUpOption(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm))
    return facade::app::kOk;
  const bool sequence = vm.count("frames") > 0;
  if (sequence) {
    for (const char* flag : {"image", "disparity", "right", "probability", "up"})
      if (vm.count(flag))
        throw facade::app::UsageError(std::string("--") + flag + " is a frame's: with --frames give it in the list (" +
                                      flag + "=...)");
  } else if (!vm.count("image")) {
    throw facade::app::UsageError("give --image with --disparity or --right (one frame), or --frames (a sequence)");
  }
  // One frame: its output set is begun before any input is read, so that a folder that cannot take it is refused at
  // once, and whatever fails later leaves the previous set as it was.
  std::optional<facade::app::OutputSet> outputs;
  if (!sequence)
    outputs.emplace(vm["out"].as<std::string>());

  Job job;
  job.settings = facade::app::frameSettings(vm);
  // A sequence's list is read and checked whole (but standard input) before any frame runs; a dataset folder brings
  // its encoding and camera, and the flags given on the command line win.
  std::optional<facade::app::FrameList> list;
  if (sequence) {
    const std::string source = vm["frames"].as<std::string>();
    list.emplace(source);
    if (list->encoding() && vm["disparity-scale"].defaulted() && vm["invalid"].defaulted())
      job.settings.encoding = *list->encoding();
    if (list->calibration() && !job.settings.rig) {
      job.settings.rig.emplace();
      job.settings.rig->calibration = *list->calibration();
      job.settings.rig->source = source + "/dataset.json";
    }
  }
  job.preset = vm["preset"].as<std::string>();
  job.seed = vm["seed"].as<unsigned>();
  facade::FacadeSegmenter::Options segmenter_options;
  try {
    segmenter_options = facade::FacadeSegmenter::Options::fromSpec(job.preset, job.settings.encoding.disparity_scale);
  } catch (const facade::InputError& e) {
    throw facade::app::UsageError(std::string("--preset: ") + e.what());
  }
  segmenter_options.candidates.seed = job.seed;
  job.depth_scale = segmenter_options.candidates.depth_scale;
  // One segmenter for every frame: its buffers stay from one frame to the next, and the facades keep their ids.
  facade::FacadeSequence facades(segmenter_options);
  if (sequence)
    return runSequence(vm["out"].as<std::string>(), *list, job, facades);

  const facade::app::FrameFiles files = facade::app::frameFiles(vm);
  facade::app::requireDisparitySource(files);
  facade::app::Classifiers classifiers(job.settings);
  const FrameOutcome outcome = detectFrame(files, job, facades, classifiers, *outputs);
  outputs->commit();
  const std::string& out = outputs->folder();
  std::cerr << "facade_detect: " << outcome.facades << " facade(s) from " << outcome.candidates
            << " candidate plane(s), " << outcome.building_px << " building pixels → " << out << "/overlay.png, " << out
            << "/planes.json\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_detect", [&] { return run(argc, argv); });
}
