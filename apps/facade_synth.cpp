// facade_synth: writes a dataset folder (docs/dataset.md) of seeded synthetic scenes with exact truth.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_common.h"
#include "facade/dataset.h"
#include "facade/synthetic_scene.h"
#include "output_set.h"

namespace po = boost::program_options;
using Json = nlohmann::ordered_json;

namespace {

constexpr int kDatasetDisparityScale = 16;  // StereoSGBM's fixed point: 1/16 px steps
constexpr int kDatasetInvalidValue = 0;
constexpr int kMaxFramePx = 8192;

std::string frameName(unsigned seed)
{
  char name[32];
  std::snprintf(name, sizeof(name), "synth_%04u", seed);
  return name;
}

std::string modeName(facade::SyntheticSceneGenerator::Mode mode)
{
  return mode == facade::SyntheticSceneGenerator::Mode::Sgbm ? "sgbm" : "noisy";
}

Json calibrationJson(const facade::StereoCalibration& c)
{
  return Json{{"f", c.focal_px}, {"B", c.baseline_m}, {"cx", c.cx_px}, {"cy", c.cy_px}};
}

Json vectorJson(const Eigen::Vector3d& v)
{
  return Json::array({v[0], v[1], v[2]});
}

Json truthJson(const facade::SyntheticScene& scene, unsigned seed, const facade::SyntheticSceneGenerator::Options& o)
{
  const facade::SyntheticSceneGenerator::Mode mode = o.mode;
  Json facades = Json::array();
  for (const facade::SyntheticFacade& f : scene.facades)
    facades.push_back(Json{{"id", f.id},
                           {"disparity_plane", vectorJson(f.disparity_plane.coefficients())},
                           {"normal_metric", vectorJson(f.metric.normal)},
                           {"distance_m", f.distance_m},
                           {"yaw_deg", f.yaw_deg},
                           {"tilt_deg", f.tilt_deg},
                           {"pixels", f.pixels}});
  Json truth{{"format", "facade-truth/1"},
             {"seed", seed},
             {"mode", modeName(mode)},
             {"calibration", calibrationJson(scene.calibration)},
             {"ground", Json{{"disparity_plane", vectorJson(scene.ground.coefficients())}}},
             {"facades", facades}};
  // Only the street layout names itself: the classic layout's truth files stay byte for byte as they were.
  if (o.layout == facade::SyntheticSceneGenerator::Layout::Street)
    truth["layout"] = "street";
  return truth;
}

facade::SyntheticSceneGenerator::Mode parseMode(const std::string& text)
{
  if (text == "noisy")
    return facade::SyntheticSceneGenerator::Mode::Noisy;
  if (text == "sgbm")
    return facade::SyntheticSceneGenerator::Mode::Sgbm;
  throw facade::app::UsageError("--mode must be noisy or sgbm, not '" + text + "'");
}

facade::SyntheticSceneGenerator::Options layoutDefaults(const std::string& text)
{
  if (text == "classic")
    return {};
  if (text == "street")
    return facade::SyntheticSceneGenerator::Options::street();
  throw facade::app::UsageError("--layout must be classic or street, not '" + text + "'");
}

double invalidPercent(const cv::Mat& disparity_px)
{
  int invalid = 0;
  for (int v = 0; v < disparity_px.rows; ++v)
    for (int u = 0; u < disparity_px.cols; ++u)
      if (!(disparity_px.at<float>(v, u) > 0.0f))
        ++invalid;
  return 100.0 * invalid / static_cast<double>(disparity_px.total());
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_synth", [&]() -> int {
    const facade::SyntheticSceneGenerator::Options defaults,
        street = facade::SyntheticSceneGenerator::Options::street();
    po::options_description options("Options");
    options.add_options()                                                                            //
        ("help", "print this help and exit")                                                         //
        ("out", po::value<std::string>()->required(), "output dataset folder (created if missing)")  //
        ("count", po::value<int>()->required(), "number of frames, >= 1")                            //
        ("seed", po::value<unsigned>()->default_value(defaults.seed),
         "seed of the first frame; frame i uses seed + i and is named synth_<seed>")  //
        ("mode", po::value<std::string>()->default_value("noisy"),
         "disparity: noisy (model of an onboard stereo camera) or sgbm (StereoSGBM on the rendered pair)")  //
        ("layout", po::value<std::string>()->default_value("classic"),
         "scene model: classic (1-4 facades facing the camera, the paper's 500x312 camera) or street (a street seen "
         "from a car, KITTI's 1242x375 camera, colour, f = 721.5 px, B = 0.54 m)")  //
        ("width", po::value<int>(),
         "frame width, px (default 500 classic, 1242 street; f, cx scale with width / that default)")  //
        ("height", po::value<int>(),
         "frame height, px (default 312 classic, 375 street; cy scales with height / that default)")  //
        ("focal", po::value<double>(),
         "focal length, px, at the layout's default width (412.6 classic, 721.5377 street)")  //
        ("baseline", po::value<double>(), "stereo baseline, m (0.14 classic, 0.54 street)")   //
        ("color",
         "write NAME_image.png and NAME_right.png as 8-bit BGR colour (their gray is cv::cvtColor BGR2GRAY of it; "
         "the classic layout is gray, written in three equal channels)")  //
        ("sky-disparity", po::value<double>(),
         ("noisy mode: share of the sky pixels given a wrong, noisy disparity in blobs, as matchers return on a "
          "textureless sky, 0..1 (default " +
          std::to_string(defaults.sky_disparity_fraction).substr(0, 3) + " classic, " +
          std::to_string(street.sky_disparity_fraction).substr(0, 3) + " street)")
             .c_str())  //
        ("probability",
         "also write NAME_probability.png: a noisy P(building) from the true mask (a stand-in for "
         "the classifier, see noisyBuildingProbability), seeded by the frame's seed");

    po::variables_map vm;
    if (!facade::app::parse(
            argc, argv, options,
            "Usage: facade_synth --out DIR --count N [--seed S] [--mode noisy|sgbm] [--layout "
            "classic|street]\n"
            "                    [--width W --height H] [--focal F] [--baseline B] [--color] "
            "[--sky-disparity S]\n"
            "Renders N seeded synthetic urban stereo scenes (facades, ground, trees, cars, people,\n"
            "sky) and writes them as a dataset folder: dataset.json and, per frame synth_<seed>, the\n"
            "left and right images, 16-bit disparity (raw = 16 D, 0 = invalid), building mask, facade\n"
            "ids, the exact planes in NAME_truth.json and a Cityscapes class map (NAME_classes.png); with\n"
            "--probability also a noisy P(building).",
            vm))
      return facade::app::kOk;

    const int count = vm["count"].as<int>();
    if (count < 1)
      throw facade::app::UsageError("--count must be >= 1");
    facade::SyntheticSceneGenerator::Options scene_options = layoutDefaults(vm["layout"].as<std::string>());
    scene_options.mode = parseMode(vm["mode"].as<std::string>());
    if (vm.count("width"))
      scene_options.width = vm["width"].as<int>();
    if (vm.count("height"))
      scene_options.height = vm["height"].as<int>();
    if (vm.count("focal"))
      scene_options.focal_px = vm["focal"].as<double>();
    if (vm.count("baseline"))
      scene_options.baseline_m = vm["baseline"].as<double>();
    if (vm.count("sky-disparity"))
      scene_options.sky_disparity_fraction = vm["sky-disparity"].as<double>();
    scene_options.color = vm.count("color") > 0;
    if (!(scene_options.focal_px > 0.0) || !(scene_options.baseline_m > 0.0))
      throw facade::app::UsageError("--focal and --baseline must be > 0");
    if (!(scene_options.sky_disparity_fraction >= 0.0 && scene_options.sky_disparity_fraction <= 1.0))
      throw facade::app::UsageError("--sky-disparity must be in 0..1");
    if (scene_options.width < 16 || scene_options.width > kMaxFramePx || scene_options.height < 16 ||
        scene_options.height > kMaxFramePx)
      throw facade::app::UsageError("--width and --height must be in 16.." + std::to_string(kMaxFramePx));
    const unsigned first_seed = vm["seed"].as<unsigned>();
    const std::string out = vm["out"].as<std::string>();
    facade::app::OutputSet outputs(out);

    const facade::DisparityEncoding encoding{kDatasetDisparityScale, kDatasetInvalidValue};
    std::vector<std::string> frames;
    facade::StereoCalibration calibration;
    for (int i = 0; i < count; ++i) {
      const unsigned seed = first_seed + static_cast<unsigned>(i);
      scene_options.seed = seed;
      const facade::SyntheticScene scene = facade::SyntheticSceneGenerator(scene_options).generate();
      calibration = scene.calibration;
      const std::string name = frameName(seed);
      const std::string prefix = outputs.path(name);
      facade::writePng(prefix + "_image.png", scene_options.color ? scene.left_color : scene.left);
      facade::writePng(prefix + "_right.png", scene_options.color ? scene.right_color : scene.right);
      facade::writeDisparity(prefix + "_disparity.png", scene.disparity, encoding);
      facade::writePng(prefix + "_building.png", scene.building);
      facade::writePng(prefix + "_facades.png", scene.facade_ids);
      facade::writePng(prefix + "_classes.png", scene.classes);
      facade::writeTextFile(prefix + "_truth.json", truthJson(scene, seed, scene_options).dump(2) + "\n");
      if (vm.count("probability")) {
        facade::ProbabilityNoise noise;
        noise.seed = seed;
        facade::writeProbabilityMap(prefix + "_probability.png",
                                    facade::noisyBuildingProbability(scene.building, noise));
      }
      frames.push_back(name);
      std::fprintf(stderr, "facade_synth: frame %d/%d %s: %zu facades, %.1f %% invalid disparity\n", i + 1, count,
                   name.c_str(), scene.facades.size(), invalidPercent(scene.disparity));
    }

    // dataset.json last, then the whole set in place: a run that fails half-way leaves nothing.
    facade::writeDatasetJson(outputs.staging(), encoding, calibration, frames);
    outputs.commit();
    std::cout << "facade_synth: wrote " << count << " frames to " << out << "\n";
    return facade::app::kOk;
  });
}
