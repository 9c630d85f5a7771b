// facade_convert: turns frames from elsewhere into a dataset folder (docs/dataset.md). Today: KITTI 2015 frames laid
// out as ../shared/data/kitti2015.

#include <iostream>
#include <string>

#include "app_common.h"
#include "facade/dataset.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_convert: turns KITTI 2015 frames (NAME_left_gray.png, NAME_right_gray.png, NAME_building_mask.png, as in\n"
    "../shared/data/kitti2015) into a dataset folder: disparity by StereoSGBM from the pair, building labels from the\n"
    "masks, no facade ids, KITTI's camera-2 calibration unless --calib is given.\n"
    "usage: facade_convert --kitti DIR --out DIR [--calib f,B,cx,cy]";

int run(int argc, char** argv)
{
  po::options_description options("options");
  options.add_options()                                                          //
      ("help,h", "print this help")                                              //
      ("kitti", po::value<std::string>()->required(), "folder of KITTI frames")  //
      ("out", po::value<std::string>()->required(), "dataset folder to write");
  facade::app::addCalibrationOption(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm))
    return facade::app::kOk;
  const auto calibration = facade::app::calibration(vm);
  const std::string out = vm["out"].as<std::string>();
  const auto frames =
      facade::convertKitti(vm["kitti"].as<std::string>(), out, calibration ? *calibration : facade::kittiCalibration());
  std::cerr << "facade_convert: " << frames.size() << " KITTI frame(s) → " << out << "/dataset.json\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_convert", [&] { return run(argc, argv); });
}
