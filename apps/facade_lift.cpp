// facade_lift: disparity PNG → organised (u, v, -depth_scale·D) PCD (and metric PCD), or organised metric PCD →
// disparity PNG.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "app_common.h"
#include "facade/errors.h"
#include "facade/pcd_io.h"
#include "facade/uvd_cloud.h"
#include "output_set.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "Usage: facade_lift --disparity D.png [--depth-scale K] [--calib f,B,cx,cy] --out DIR\n"
    "       facade_lift --cloud C.pcd --calib f,B,cx,cy --out D.png\n"
    "The first form writes DIR/cloud.pcd, the organised cloud (u, v, -K*D), and with --calib DIR/cloud_metric.pcd\n"
    "in metres. The second converts an organised metric cloud (e.g. a depth camera's) to disparity D = f*B/Z.\n"
    "--disparity-scale and --invalid give the encoding of the disparity PNG read or written.";

int liftDisparity(const po::variables_map& vm)
{
  const double depth_scale = vm.count("depth-scale") ? vm["depth-scale"].as<double>() : 1.0;
  if (!(std::isfinite(depth_scale) && depth_scale > 0.0))
    throw facade::app::UsageError("--depth-scale must be a finite number > 0");
  const std::optional<facade::StereoCalibration> calibration = facade::app::calibration(vm);
  const std::string disparity_path = vm["disparity"].as<std::string>();
  const cv::Mat disparity_px = facade::readDisparity(disparity_path, facade::app::disparityEncoding(vm));
  facade::app::requireFrameSize(disparity_px.size(), disparity_path);
  facade::app::requireUsableDisparity(disparity_px, disparity_path);

  const std::filesystem::path out = vm["out"].as<std::string>();
  facade::app::OutputSet outputs(out.string());
  facade::writePcd(outputs.path("cloud.pcd"), facade::uvdCloudFromDisparity(disparity_px, depth_scale));
  if (calibration)
    facade::writePcd(outputs.path("cloud_metric.pcd"), facade::metricCloudFromDisparity(disparity_px, *calibration));
  outputs.commit();
  std::cout << "facade_lift: wrote " << (out / "cloud.pcd").string() << " (" << disparity_px.cols << "x"
            << disparity_px.rows << ", " << facade::countValidDisparities(disparity_px) << " valid points)\n";
  if (calibration)
    std::cout << "facade_lift: wrote " << (out / "cloud_metric.pcd").string() << "\n";
  return facade::app::kOk;
}

int disparityFromCloud(const po::variables_map& vm)
{
  if (vm.count("depth-scale"))
    throw facade::app::UsageError("--depth-scale applies to --disparity only");
  const std::optional<facade::StereoCalibration> calibration = facade::app::calibration(vm);
  if (!calibration)
    throw facade::app::UsageError("--cloud needs --calib f,B,cx,cy to convert depth to disparity (D = f*B/Z)");
  const facade::DisparityEncoding encoding = facade::app::disparityEncoding(vm);

  const std::string cloud_path = vm["cloud"].as<std::string>();
  const pcl::PointCloud<pcl::PointXYZ> cloud = facade::readPcdXYZ(cloud_path);
  if (!cloud.isOrganized())
    throw facade::InputError(cloud_path + ": cloud is not organised (height 1, " + std::to_string(cloud.size()) +
                             " points); expected an organised metric cloud, one point per pixel");
  const cv::Mat disparity_px = facade::disparityFromMetricCloud(cloud, *calibration);

  const std::string out = vm["out"].as<std::string>();
  facade::writeDisparity(out, disparity_px, encoding);
  std::cout << "facade_lift: wrote " << out << " (" << disparity_px.cols << "x" << disparity_px.rows << ", "
            << facade::countValidDisparities(disparity_px) << " valid pixels)\n";
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_lift", [&]() -> int {
    po::options_description options("Options");
    options.add_options()                                                                                    //
        ("help", "print this help and exit")                                                                 //
        ("disparity", po::value<std::string>(), "input disparity map (16-bit PNG; 8-bit and PGM accepted)")  //
        ("cloud", po::value<std::string>(), "input organised metric cloud (PCD with x, y, z in metres)")     //
        ("out", po::value<std::string>()->required(),
         "output folder (with --disparity) or disparity PNG (with --cloud)")  //
        ("depth-scale", po::value<double>(), "k in (u, v, -k*D), with --disparity (default 1)");
    facade::app::addDisparityEncodingOptions(options);
    facade::app::addCalibrationOption(options);

    po::variables_map vm;
    if (!facade::app::parse(argc, argv, options, kUsage, vm, facade::app::OutputKind::kByMode))
      return facade::app::kOk;
    if (vm.count("disparity") == vm.count("cloud"))
      throw facade::app::UsageError("give exactly one of --disparity and --cloud");
    // --out is a folder from a disparity map and a file from a cloud.
    facade::app::requireWritableOutput(vm["out"].as<std::string>(), vm.count("cloud")
                                                                        ? facade::app::OutputKind::kFile
                                                                        : facade::app::OutputKind::kFolder);
    return vm.count("disparity") ? liftDisparity(vm) : disparityFromCloud(vm);
  });
}
