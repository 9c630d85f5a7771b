// facade_convert: turns frames from elsewhere into a dataset folder (docs/dataset.md). Today: KITTI 2015 frames laid
// out as ../shared/data/kitti2015.

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "app_common.h"
#include "facade/dataset.h"
#include "output_set.h"

namespace po = boost::program_options;

namespace {

std::vector<std::string> splitNames(const po::variables_map& vm, const char* key)
{
  std::vector<std::string> names;
  if (!vm.count(key))
    return names;
  std::stringstream in(vm[key].as<std::string>());
  for (std::string name; std::getline(in, name, ',');) {
    if (name.empty())
      throw facade::app::UsageError(std::string("--") + key + ": an empty frame name");
    names.push_back(name);
  }
  return names;
}

constexpr const char* kUsage =
    "facade_convert: turns KITTI 2015 frames laid out as ../shared/data/kitti2015 or kitti2015-semantic\n"
    "(NAME_left_rgb.png or NAME_left_gray.png, NAME_right_*.png, NAME_building_mask.png, NAME_semantic_approx.png,\n"
    "NAME_disp_gt_u16.png) into a dataset folder: the colour image when there is one, the right image (the disparity\n"
    "is computed from the pair when the dataset is read), building labels, Cityscapes classes and the LiDAR disparity\n"
    "where given, KITTI's camera-2 calibration unless --calib is given; a folder without right images becomes an\n"
    "appearance-only dataset.\n"
    "usage: facade_convert --kitti DIR --out DIR [--calib f,B,cx,cy] [--only A,B,...] [--exclude A,B,...]";

int run(int argc, char** argv)
{
  po::options_description options("options");
  options.add_options()                                                                         //
      ("help,h", "print this help")                                                             //
      ("kitti", po::value<std::string>()->required(), "folder of KITTI frames")                 //
      ("out", po::value<std::string>()->required(), "dataset folder to write")                  //
      ("only", po::value<std::string>(), "comma-separated frame names to take (default: all)")  //
      ("exclude", po::value<std::string>(), "comma-separated frame names to leave out (e.g. a validation slice)");
  facade::app::addCalibrationOption(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm))
    return facade::app::kOk;
  const auto calibration = facade::app::calibration(vm);
  const std::string out = vm["out"].as<std::string>();
  facade::KittiConversion conversion;
  if (calibration)
    conversion.calibration = *calibration;
  conversion.only = splitNames(vm, "only");
  conversion.exclude = splitNames(vm, "exclude");
  facade::app::OutputSet outputs(out);
  const auto frames = facade::convertKitti(vm["kitti"].as<std::string>(), outputs.staging(), conversion);
  outputs.commit();
  std::cerr << "facade_convert: " << frames.size() << " KITTI frame(s) → " << out << "/dataset.json\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_convert", [&] { return run(argc, argv); });
}
