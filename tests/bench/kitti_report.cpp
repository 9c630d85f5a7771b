// kitti_report: candidate planes of the KITTI 2015 frames checked against their ground-truth disparity.
//
//   kitti_report --data ../shared/data/kitti2015 --out docs/images [--frames 000000_10,000001_10]
//
// For each frame: SGBM disparity (StereoMatcher defaults) → PlaneCandidateExtractor (Options::defaults(16),
// calibrated) → docs/images/kitti_<frame>_candidates.png (support labels over the left image) and, on stdout, a
// markdown section with the SGBM-vs-GT disparity error and one table row per candidate. Deterministic: the same
// data give the same bytes (no timings are printed).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "disparity_error.h"
#include "facade/calibration.h"
#include "facade/errors.h"
#include "facade/io.h"
#include "facade/overlay.h"
#include "facade/plane_candidates.h"
#include "facade/stereo.h"

namespace {

using facade::test::disparityError;
using facade::test::DisparityError;
using facade::test::kBadPixelPx;
using facade::test::quantile;

// KITTI 2015 training, camera 2 (../shared/data/README.md).
const facade::StereoCalibration kKittiCalibration{721.5377, 0.5327, 609.5593, 172.854};
const facade::DisparityEncoding kKittiGtEncoding{256.0, 0};
const char* const kDefaultFrames[] = {"000000_10", "000001_10", "000002_10"};

constexpr const char* kUsage =
    "usage: kitti_report --data DIR --out DIR [--frames NAME,NAME,...]\n"
    "  --data    folder with <frame>_left_gray.png, _right_gray.png, _disp_gt_u16.png, _building_mask.png\n"
    "  --out     folder for kitti_<frame>_candidates.png (created)\n"
    "  --frames  frames to process (default 000000_10,000001_10,000002_10)\n"
    "prints a markdown report to stdout\n";

std::string fixed(double value, int digits)
{
  if (!std::isfinite(value))
    return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

int run(int argc, char** argv)
{
  std::string data, out;
  std::vector<std::string> frames(std::begin(kDefaultFrames), std::end(kDefaultFrames));
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (i + 1 >= argc || (arg != "--data" && arg != "--out" && arg != "--frames")) {
      std::cerr << "kitti_report: unknown or incomplete argument '" << arg << "'\n" << kUsage;
      return 1;
    }
    const std::string value = argv[++i];
    if (arg == "--data")
      data = value;
    else if (arg == "--out")
      out = value;
    else {
      frames.clear();
      std::stringstream list(value);
      for (std::string name; std::getline(list, name, ',');)
        if (!name.empty())
          frames.push_back(name);
    }
  }
  if (data.empty() || out.empty() || frames.empty()) {
    std::cerr << "kitti_report: --data and --out are required\n" << kUsage;
    return 1;
  }
  std::filesystem::create_directories(out);
  // Image links are relative to the folder above --out, where docs/kitti.md sits for --out docs/images.
  std::filesystem::path link_dir = std::filesystem::path(out);
  if (link_dir.filename().empty())
    link_dir = link_dir.parent_path();
  link_dir = link_dir.filename();

  const auto options = facade::PlaneCandidateExtractor::Options::defaults(16.0);
  std::cout << "Stereo: `facade::StereoMatcher` defaults. Candidates: `PlaneCandidateExtractor::Options::defaults(16)` "
               "(seed "
            << options.seed << ", " << options.sampling.sample_count << " samples per round, "
            << options.sampling.rounds << " round(s), depth_scale " << options.depth_scale << ", inlier threshold "
            << fixed(options.thresholdPx(), 2) << " px, max_planes " << options.ransac.max_planes
            << ", min_support_share " << fixed(100.0 * options.refit.min_support_share, 3)
            << " % of the frame). Calibration f = " << kKittiCalibration.focal_px
            << " px, B = " << kKittiCalibration.baseline_m << " m, cx = " << kKittiCalibration.cx_px
            << ", cy = " << kKittiCalibration.cy_px << ".\n";

  for (const std::string& frame : frames) {
    const std::string base = (std::filesystem::path(data) / frame).string();
    const cv::Mat left = facade::readGrayImage(base + "_left_gray.png");
    const cv::Mat right = facade::readGrayImage(base + "_right_gray.png");
    const cv::Mat gt = facade::readDisparity(base + "_disp_gt_u16.png", kKittiGtEncoding);
    const cv::Mat building = facade::readMask(base + "_building_mask.png");
    facade::requireSize(gt, left.size(), base + "_disp_gt_u16.png", "the left image");
    facade::requireSize(building, left.size(), base + "_building_mask.png", "the left image");

    const cv::Mat sgbm = facade::StereoMatcher().compute(left, right);
    const DisparityError error = disparityError(sgbm, gt, building);
    const facade::PlaneCandidates found = facade::PlaneCandidateExtractor(options).extract(sgbm, kKittiCalibration);

    const std::string image_name = "kitti_" + frame + "_candidates.png";
    facade::writePng((std::filesystem::path(out) / image_name).string(),
                     facade::renderLabelOverlay(left, facade::supportLabels(found)));

    std::cout << "\n### " << frame << "\n\n"
              << "SGBM against the ground truth (" << error.gt_pixels << " GT pixels; valid SGBM density "
              << fixed(100.0 * error.density, 1) << " % of the frame, covering "
              << fixed(100.0 * error.covered / std::max(1, error.gt_pixels), 1) << " % of the GT pixels):\n\n"
              << "- |SGBM − GT| median " << fixed(error.median_px, 2) << " px, 90th percentile "
              << fixed(error.p90_px, 2) << " px, " << fixed(100.0 * error.bad_share, 1) << " % above "
              << fixed(kBadPixelPx, 0) << " px; signed median (SGBM − GT) " << fixed(error.signed_median_px, 2)
              << " px\n"
              << "- on the " << error.building_covered << " covered GT pixels of the building mask: median "
              << fixed(error.building_median_px, 2) << " px, signed median "
              << fixed(error.building_signed_median_px, 2) << " px\n\n"
              << "Candidates: " << found.planes.size() << " (stop: " << facade::toString(found.stop) << ", "
              << found.usable_samples << " of " << found.samples.size() << " samples with a finite normal, "
              << found.clustered_samples << " clustered). Residuals are |plane − GT| on the GT pixels of each "
              << "candidate's support; \"building\" is the same on the building mask (pixel count in brackets).\n\n"
              << "| id | colour | support px | GT px | median px | p90 px | median on building px | "
                 "RMS fit vs SGBM px | metric normal (x, y, z) | distance m | normal elevation ° | building share |\n"
              << "|---:|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|\n";
    const int width = left.cols;
    for (const auto& c : found.planes) {
      std::vector<double> residuals, building_residuals;
      int on_building = 0;
      for (const auto i : c.support.indices) {
        const int u = i % width, v = i / width;
        const bool is_building = building.at<std::uint8_t>(v, u) != 0;
        on_building += is_building;
        const float g = gt.at<float>(v, u);
        if (!std::isfinite(g))
          continue;
        const double r = std::abs(c.plane.disparityAt(u, v) - g);
        residuals.push_back(r);
        if (is_building)
          building_residuals.push_back(r);
      }
      const std::size_t gt_count = residuals.size();
      const double median = quantile(residuals, 0.5), p90 = quantile(residuals, 0.9);
      const double building_median = quantile(building_residuals, 0.5);
      const facade::MetricPlane metric = c.plane.metric(kKittiCalibration);
      const Eigen::Vector3d& n = metric.normal;
      const cv::Scalar bgr = facade::labelColour(c.id);
      char colour[8];
      std::snprintf(colour, sizeof colour, "#%02x%02x%02x", static_cast<unsigned>(std::lround(bgr[2])) & 0xffu,
                    static_cast<unsigned>(std::lround(bgr[1])) & 0xffu,
                    static_cast<unsigned>(std::lround(bgr[0])) & 0xffu);
      std::cout << "| " << c.id << " | `" << colour << "` | " << c.support.indices.size() << " | " << gt_count << " | "
                << fixed(median, 2) << " | " << fixed(p90, 2) << " | " << fixed(building_median, 2) << " ("
                << building_residuals.size() << ") | " << fixed(c.residual_rms_px, 3) << " | (" << fixed(n.x(), 3)
                << ", " << fixed(n.y(), 3) << ", " << fixed(n.z(), 3) << ") | " << fixed(metric.distance_m, 2) << " | "
                << fixed(std::asin(std::min(1.0, std::abs(n.y()))) * 180.0 / M_PI, 1) << " | "
                << fixed(100.0 * on_building / std::max<std::size_t>(1, c.support.indices.size()), 1) << " % |\n";
    }
    std::cout << "\n![" << frame << " candidates](" << (link_dir / image_name).string() << ")\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv)
{
  try {
    return run(argc, argv);
  } catch (const facade::InputError& e) {
    std::cerr << "kitti_report: " << e.what() << "\n";
    return 2;
  } catch (const facade::IoError& e) {
    std::cerr << "kitti_report: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "kitti_report: " << e.what() << "\n";
    return 3;
  }
}
