// facade_synth: writes a dataset folder (DESIGN.md, "Dataset folder") of seeded synthetic scenes with exact truth.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app_common.h"
#include "facade/dataset.h"
#include "facade/synthetic_scene.h"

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

Json truthJson(const facade::SyntheticScene& scene, unsigned seed, facade::SyntheticSceneGenerator::Mode mode)
{
  Json facades = Json::array();
  for (const facade::SyntheticFacade& f : scene.facades)
    facades.push_back(Json{{"id", f.id},
                           {"disparity_plane", vectorJson(f.disparity_plane.coefficients())},
                           {"normal_metric", vectorJson(f.metric.normal)},
                           {"distance_m", f.distance_m},
                           {"yaw_deg", f.yaw_deg},
                           {"tilt_deg", f.tilt_deg},
                           {"pixels", f.pixels}});
  return Json{{"format", "facade-truth/1"},
              {"seed", seed},
              {"mode", modeName(mode)},
              {"calibration", calibrationJson(scene.calibration)},
              {"ground", Json{{"disparity_plane", vectorJson(scene.ground.coefficients())}}},
              {"facades", facades}};
}

facade::SyntheticSceneGenerator::Mode parseMode(const std::string& text)
{
  if (text == "noisy")
    return facade::SyntheticSceneGenerator::Mode::Noisy;
  if (text == "sgbm")
    return facade::SyntheticSceneGenerator::Mode::Sgbm;
  throw facade::app::UsageError("--mode must be noisy or sgbm, not '" + text + "'");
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
    const facade::SyntheticSceneGenerator::Options defaults;
    po::options_description options("Options");
    options.add_options()                                                                            //
        ("help", "print this help and exit")                                                         //
        ("out", po::value<std::string>()->required(), "output dataset folder (created if missing)")  //
        ("count", po::value<int>()->required(), "number of frames, >= 1")                            //
        ("seed", po::value<unsigned>()->default_value(defaults.seed),
         "seed of the first frame; frame i uses seed + i and is named synth_<seed>")  //
        ("mode", po::value<std::string>()->default_value("noisy"),
         "disparity: noisy (model of an onboard stereo camera) or sgbm (StereoSGBM on the rendered pair)")            //
        ("width", po::value<int>()->default_value(defaults.width), "frame width, px (f, cx scale with width/500)")    //
        ("height", po::value<int>()->default_value(defaults.height), "frame height, px (cy scales with height/312)")  //
        ("probability",
         "also write NAME_probability.png: a noisy P(building) from the true mask (a stand-in for "
         "the classifier, see noisyBuildingProbability), seeded by the frame's seed");

    po::variables_map vm;
    if (!facade::app::parse(argc, argv, options,
                            "Usage: facade_synth --out DIR --count N [--seed S] [--mode noisy|sgbm] [--width W "
                            "--height H]\n"
                            "Renders N seeded synthetic urban stereo scenes (facades, ground, trees, cars, people,\n"
                            "sky) and writes them as a dataset folder: dataset.json and, per frame synth_<seed>, the\n"
                            "left and right images, 16-bit disparity (raw = 16 D, 0 = invalid), building mask, facade\n"
                            "ids and the exact planes in NAME_truth.json; with --probability also a noisy P(building).",
                            vm))
      return facade::app::kOk;

    const int count = vm["count"].as<int>();
    if (count < 1)
      throw facade::app::UsageError("--count must be >= 1");
    facade::SyntheticSceneGenerator::Options scene_options;
    scene_options.mode = parseMode(vm["mode"].as<std::string>());
    scene_options.width = vm["width"].as<int>();
    scene_options.height = vm["height"].as<int>();
    if (scene_options.width < 16 || scene_options.width > kMaxFramePx || scene_options.height < 16 ||
        scene_options.height > kMaxFramePx)
      throw facade::app::UsageError("--width and --height must be in 16.." + std::to_string(kMaxFramePx));
    const unsigned first_seed = vm["seed"].as<unsigned>();
    const std::string out = vm["out"].as<std::string>();
    facade::app::makeOutputDir(out);

    const facade::DisparityEncoding encoding{kDatasetDisparityScale, kDatasetInvalidValue};
    std::vector<std::string> frames;
    facade::StereoCalibration calibration;
    for (int i = 0; i < count; ++i) {
      const unsigned seed = first_seed + static_cast<unsigned>(i);
      scene_options.seed = seed;
      const facade::SyntheticScene scene = facade::SyntheticSceneGenerator(scene_options).generate();
      calibration = scene.calibration;
      const std::string name = frameName(seed);
      const std::string prefix = out + "/" + name;
      facade::writePng(prefix + "_image.png", scene.left);
      facade::writePng(prefix + "_right.png", scene.right);
      facade::writeDisparity(prefix + "_disparity.png", scene.disparity, encoding);
      facade::writePng(prefix + "_building.png", scene.building);
      facade::writePng(prefix + "_facades.png", scene.facade_ids);
      facade::writeTextFile(prefix + "_truth.json", truthJson(scene, seed, scene_options.mode).dump(2) + "\n");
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

    // Written last: a folder whose run failed half-way has no dataset.json and is not mistaken for a dataset.
    facade::writeDatasetJson(out, encoding, calibration, frames);
    std::cout << "facade_synth: wrote " << count << " frames to " << out << "\n";
    return facade::app::kOk;
  });
}
