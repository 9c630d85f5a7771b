// facade_stereo: a rectified stereo pair → 16-bit disparity PNG, with OpenCV's StereoSGBM.

#include <iomanip>
#include <iostream>

#include "app_common.h"
#include "facade/stereo.h"
#include "facade/uvd_cloud.h"

namespace po = boost::program_options;

int main(int argc, char** argv)
{
  return facade::app::run("facade_stereo", [&]() -> int {
    const facade::StereoMatcher::Options defaults;
    po::options_description options("Options");
    options.add_options()                                                                                            //
        ("help", "print this help and exit")                                                                         //
        ("image", po::value<std::string>()->required(), "rectified left image (PNG/PGM, 8/16-bit, gray or colour)")  //
        ("right", po::value<std::string>()->required(), "rectified right image, same size as --image")               //
        ("out", po::value<std::string>()->required(), "output disparity map (16-bit PNG)")                           //
        ("num-disparities", po::value<int>()->default_value(defaults.num_disparities),
         "disparity search range, a multiple of 16 (0 = from the width)")  //
        ("block-size", po::value<int>()->default_value(defaults.block_size), "SGBM block size, odd, 1..11");
    facade::app::addDisparityEncodingOptions(options);

    po::variables_map vm;
    if (!facade::app::parse(argc, argv, options,
                            "Usage: facade_stereo --image L.png --right R.png --out D.png [options]\n"
                            "Computes the disparity of the left image against the right one (StereoSGBM) and writes\n"
                            "it as raw = round(D * disparity-scale), invalid pixels = --invalid.",
                            vm))
      return facade::app::kOk;
    const facade::DisparityEncoding encoding = facade::app::disparityEncoding(vm);

    const std::string left_path = vm["image"].as<std::string>();
    const std::string right_path = vm["right"].as<std::string>();
    const cv::Mat left = facade::readGrayImage(left_path);
    const cv::Mat right = facade::readGrayImage(right_path);
    facade::requireSize(right, left.size(), right_path, "left image " + left_path);

    facade::StereoMatcher::Options matcher_options;
    matcher_options.num_disparities = vm["num-disparities"].as<int>();
    matcher_options.block_size = vm["block-size"].as<int>();
    const cv::Mat disparity_px = facade::StereoMatcher(matcher_options).compute(left, right);

    const std::string out = vm["out"].as<std::string>();
    facade::writeDisparity(out, disparity_px, encoding);
    const int valid = facade::countValidDisparities(disparity_px);
    std::cout << "facade_stereo: wrote " << out << " (" << disparity_px.cols << "x" << disparity_px.rows << ", "
              << valid << " valid pixels, " << std::fixed << std::setprecision(1)
              << 100.0 * valid / disparity_px.total() << " %)\n";
    return facade::app::kOk;
  });
}
