// facade_stereo: a stereo pair → 16-bit disparity PNG, with OpenCV's StereoSGBM; an unrectified pair is rectified
// first with the calibration file of --calib.

#include <iomanip>
#include <iostream>

#include "app_common.h"
#include "facade/io.h"
#include "facade/stereo.h"
#include "facade/uvd_cloud.h"

namespace po = boost::program_options;

int main(int argc, char** argv)
{
  return facade::app::run("facade_stereo", [&]() -> int {
    const facade::StereoMatcher::Options defaults;
    po::options_description options("Options");
    options.add_options()                                                                                         //
        ("help", "print this help and exit")                                                                      //
        ("image", po::value<std::string>()->required(), "left image (PNG/PGM, 8/16-bit, gray or colour)")         //
        ("right", po::value<std::string>()->required(), "right image, same size and kind as --image")             //
        ("out", po::value<std::string>()->required(), "output disparity map (16-bit PNG)")                        //
        ("rectified-left", po::value<std::string>(), "also write the left image the disparity belongs to (PNG)")  //
        ("rectified-right", po::value<std::string>(), "also write the matched right image (PNG)")                 //
        ("num-disparities", po::value<int>()->default_value(defaults.num_disparities),
         "disparity search range, a multiple of 16 (0 = from the width; with --calib: from f·B / 3 m)")  //
        ("block-size", po::value<int>()->default_value(defaults.block_size), "SGBM block size, odd, 1..11");
    facade::app::addDisparityEncodingOptions(options);
    facade::app::addCalibrationOption(options);

    po::variables_map vm;
    if (!facade::app::parse(argc, argv, options,
                            "Usage: facade_stereo --image L.png --right R.png --out D.png [--calib FILE] [options]\n"
                            "Computes the disparity of the left image against the right one (StereoSGBM) and writes\n"
                            "it as raw = round(D * disparity-scale), invalid pixels = --invalid. The pair must be\n"
                            "rectified, or --calib must name a calibration file that rectifies it (KITTI\n"
                            "calib_cam_to_cam.txt, OpenCV YAML/XML: see docs/calibration.md); the disparity is\n"
                            "then that of the rectified left image (--rectified-left writes it, in colour for a\n"
                            "colour pair).",
                            vm, facade::app::OutputKind::kFile))
      return facade::app::kOk;
    const facade::app::FrameSettings settings = facade::app::frameSettings(vm);
    const facade::DisparityEncoding& encoding = settings.encoding;
    const facade::app::LoadedPair pair = facade::app::loadStereoPair(facade::app::frameFiles(vm), settings);

    // With a calibration the search range follows the camera (StereoMatcher::Options::forCalibration).
    const auto camera = settings.calibration();
    facade::StereoMatcher::Options matcher_options =
        camera ? facade::StereoMatcher::Options::forCalibration(*camera) : facade::StereoMatcher::Options();
    if (!vm["num-disparities"].defaulted() || !camera)
      matcher_options.num_disparities = vm["num-disparities"].as<int>();
    matcher_options.block_size = vm["block-size"].as<int>();
    const cv::Mat disparity_px = facade::StereoMatcher(matcher_options).compute(pair.left, pair.right);

    const std::string out = vm["out"].as<std::string>();
    facade::writeDisparity(out, disparity_px, encoding);
    // The matched images, in colour when the pair is: rectified again from the colour files.
    const auto write_image = [&](const char* flag, const char* image_flag, const cv::Mat& matched, bool left) {
      if (!vm.count(flag))
        return;
      cv::Mat image = matched;
      if (pair.colour) {
        image = facade::readColorImage(vm[image_flag].as<std::string>());
        if (pair.rectifier)
          image = left ? pair.rectifier->rectifyLeft(image) : pair.rectifier->rectifyRight(image);
      }
      facade::writePng(vm[flag].as<std::string>(), image);
    };
    write_image("rectified-left", "image", pair.left, true);
    write_image("rectified-right", "right", pair.right, false);

    const int valid = facade::countValidDisparities(disparity_px);
    std::cout << "facade_stereo: " << (pair.rectifier ? "rectified the pair, " : "") << "wrote " << out << " ("
              << disparity_px.cols << "x" << disparity_px.rows << ", " << valid << " valid pixels, " << std::fixed
              << std::setprecision(1) << 100.0 * valid / disparity_px.total() << " %)\n";
    return facade::app::kOk;
  });
}
