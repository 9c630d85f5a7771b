#include "facade/synthetic_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "facade/errors.h"
#include "facade/stereo.h"
#include "synthetic_classic.h"
#include "synthetic_common.h"
#include "synthetic_street.h"

namespace facade {
namespace {

using namespace synthetic;           // the renderers' shared toolkit (synthetic_common.h)
using namespace synthetic::classic;  // the classic layout (synthetic_classic.h)

// ---- frame -------------------------------------------------------------------------------------------------------
constexpr int kMinFramePx = 16;
constexpr int kMaxFramePx = 16384;
constexpr int kMaxFacadesLimit = 16;
constexpr double kMaxCameraTiltDeg = 10.0;  // street camera pitch / roll: beyond this it is no longer "level"

void validate(const Options& o)
{
  const auto require = [](bool ok, const std::string& what) {
    if (!ok)
      throw InputError("SyntheticSceneGenerator::Options: " + what);
  };
  require(o.width >= kMinFramePx && o.height >= kMinFramePx && o.width <= kMaxFramePx && o.height <= kMaxFramePx,
          "width and height must be in " + std::to_string(kMinFramePx) + ".." + std::to_string(kMaxFramePx) + " px");
  require(std::isfinite(o.focal_px) && o.focal_px > 0.0, "focal_px must be > 0");
  require(std::isfinite(o.baseline_m) && o.baseline_m > 0.0, "baseline_m must be > 0");
  require(std::isfinite(o.cx_px) && std::isfinite(o.cy_px), "cx_px and cy_px must be finite");
  require(std::isfinite(o.camera_height_m) && o.camera_height_m > 0.0, "camera_height_m must be > 0");
  require(o.min_facades >= 0 && o.min_facades <= o.max_facades && o.max_facades <= kMaxFacadesLimit,
          "need 0 <= min_facades <= max_facades <= " + std::to_string(kMaxFacadesLimit));
  require(std::isfinite(o.min_distance_m) && std::isfinite(o.max_distance_m) && o.min_distance_m >= kMinFaceDepthM &&
              o.min_distance_m < o.max_distance_m,
          "need " + std::to_string(kMinFaceDepthM) + " <= min_distance_m < max_distance_m");
  require(o.max_tilt_deg >= 0.0 && o.max_tilt_deg <= 30.0, "max_tilt_deg must be in [0, 30]");
  require(o.max_clutter >= 0, "max_clutter must be >= 0");
  require(o.quantisation_px >= 0.0 && o.noise_px >= 0.0 && o.noise_px_far >= 0.0,
          "quantisation_px, noise_px and noise_px_far must be >= 0");
  require(o.max_range_m > 0.0, "max_range_m must be > 0");
  require(o.invalid_left_border_px >= -1, "invalid_left_border_px must be >= -1");
  require(o.layout == SyntheticSceneGenerator::Layout::Classic || o.layout == SyntheticSceneGenerator::Layout::Street,
          "unknown layout");
  require(std::isfinite(o.reference_width_px) && std::isfinite(o.reference_height_px) &&
              o.reference_width_px >= kMinFramePx && o.reference_height_px >= kMinFramePx &&
              o.reference_width_px <= kMaxFramePx && o.reference_height_px <= kMaxFramePx,
          "reference_width_px and reference_height_px must be in " + std::to_string(kMinFramePx) + ".." +
              std::to_string(kMaxFramePx) + " px");
  require(o.sky_disparity_fraction >= 0.0 && o.sky_disparity_fraction <= 1.0,
          "sky_disparity_fraction must be in [0, 1]");
  require(o.max_camera_pitch_deg >= 0.0 && o.max_camera_pitch_deg <= kMaxCameraTiltDeg &&
              o.max_camera_roll_deg >= 0.0 && o.max_camera_roll_deg <= kMaxCameraTiltDeg,
          "max_camera_pitch_deg and max_camera_roll_deg must be in [0, " + std::to_string(kMaxCameraTiltDeg) + "]");
  require(o.camera_height_jitter_m >= 0.0 && o.camera_height_jitter_m < 0.5 * o.camera_height_m,
          "camera_height_jitter_m must be in [0, camera_height_m / 2)");
}

/// The Cityscapes class of a classic scene's surface: trunks are vegetation, as Cityscapes labels them.
std::uint8_t cityscapesId(SurfaceKind kind)
{
  switch (kind) {
    case SurfaceKind::Sky:
      return kSky;
    case SurfaceKind::Ground:
      return kRoad;
    case SurfaceKind::Facade:
      return kBuilding;
    case SurfaceKind::Leaves:
    case SurfaceKind::Bark:
      return kVegetation;
    case SurfaceKind::Car:
      return kCar;
    case SurfaceKind::Person:
      return kPerson;
  }
  return kUnlabelled;
}

}  // namespace

SyntheticSceneGenerator::Options SyntheticSceneGenerator::Options::street()
{
  // KITTI's rectified camera 2 and its rig (README of ../shared/data): f, cx, cy for 1242×375, B ≈ 0.54 m, the
  // camera 1.65 m above the road.
  Options o;
  o.layout = Layout::Street;
  o.width = 1242;
  o.height = 375;
  o.reference_width_px = 1242.0;
  o.reference_height_px = 375.0;
  o.focal_px = 721.5377;
  o.cx_px = 609.5593;
  o.cy_px = 172.854;
  o.baseline_m = 0.54;
  o.camera_height_m = 1.65;
  o.camera_height_jitter_m = 0.15;
  o.max_camera_pitch_deg = 1.5;
  o.max_camera_roll_deg = 1.5;
  // The noise model's depth range and the camera's useful range for a 0.54 m baseline.
  o.min_distance_m = 5.0;
  o.max_distance_m = 60.0;
  o.noise_px = 0.1;
  o.noise_px_far = 0.3;
  o.max_range_m = 80.0;
  o.sky_disparity_fraction = 0.4;
  return o;
}

SyntheticScene SyntheticSceneGenerator::generate() const
{
  const Options& opt = options_;
  validate(opt);
  if (opt.layout == Layout::Street)
    return renderStreetScene(opt);
  const FrameGeometry frame = outputFrame(opt);
  const Scene scene = sampleScene(opt);
  const View left = renderView(scene, frame, 0.0);
  const View right = renderView(scene, frame, frame.calibration.baseline_m);

  SyntheticScene out;
  out.calibration = frame.calibration;
  Random left_noise(opt.seed, kLeftImageNoiseStream), right_noise(opt.seed, kRightImageNoiseStream);
  out.left = toImage(left, frame, left_noise);
  out.right = toImage(right, frame, right_noise);

  // Facades hidden in this frame are dropped; the visible ones are numbered 1..N in layout order.
  std::vector<int> pixels(scene.facades.size(), 0);
  for (const std::int32_t s : left.surface)
    if (s >= kFirstFacadeSurface)
      if (scene.surfaces[static_cast<std::size_t>(s)].kind == SurfaceKind::Facade)
        ++pixels[static_cast<std::size_t>(s - kFirstFacadeSurface)];
  std::vector<std::uint16_t> id_of(scene.facades.size(), 0);
  for (std::size_t i = 0; i < scene.facades.size(); ++i) {
    if (pixels[i] == 0)
      continue;
    const Facade& f = scene.facades[i];
    SyntheticFacade sf;
    sf.id = static_cast<int>(out.facades.size()) + 1;
    sf.metric = f.plane;
    sf.disparity_plane = Plane::fromMetric(f.plane, frame.calibration);
    sf.distance_m = f.plane.distance_m;
    sf.yaw_deg = f.yaw_deg;
    sf.tilt_deg = f.tilt_deg;
    sf.pixels = pixels[i];
    id_of[i] = static_cast<std::uint16_t>(sf.id);
    out.facades.push_back(sf);
  }

  out.disparity_exact.create(frame.height, frame.width, CV_32FC1);
  out.building.create(frame.height, frame.width, CV_8UC1);
  out.facade_ids.create(frame.height, frame.width, CV_16UC1);
  out.clutter.create(frame.height, frame.width, CV_8UC1);
  out.classes.create(frame.height, frame.width, CV_8UC1);
  const double fb = frame.calibration.focalBaseline();
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const auto i = static_cast<std::size_t>(v * frame.width + u);
      const double depth = left.depth[i];
      out.disparity_exact.at<float>(v, u) = std::isfinite(depth) ? static_cast<float>(fb / depth) : kInvalidDisparity;
      const std::int32_t s = left.surface[i];
      const SurfaceKind kind = scene.surfaces[static_cast<std::size_t>(s)].kind;
      const bool facade = kind == SurfaceKind::Facade;
      const bool clutter = kind == SurfaceKind::Leaves || kind == SurfaceKind::Bark || kind == SurfaceKind::Car ||
                           kind == SurfaceKind::Person;
      out.clutter.at<std::uint8_t>(v, u) = clutter ? 255 : 0;
      out.classes.at<std::uint8_t>(v, u) = cityscapesId(kind);
      const std::uint16_t id = facade ? id_of[static_cast<std::size_t>(s - kFirstFacadeSurface)] : 0;
      out.facade_ids.at<std::uint16_t>(v, u) = id;
      out.building.at<std::uint8_t>(v, u) = id > 0 ? 255 : 0;
    }
  out.ground = Plane::fromMetric({Vec3::UnitY(), opt.camera_height_m}, frame.calibration);

  if (opt.mode == Mode::Sgbm) {
    // StereoSGBM as it ran when these scenes were made (no band matching, no texture gate): a fixed reference.
    out.disparity = StereoMatcher(StereoMatcher::Options::plainSgbm()).compute(out.left, out.right);
  } else {
    Random disparity_noise(opt.seed, kDisparityNoiseStream);
    out.disparity = simulateCamera(left, right, frame, opt, disparity_noise);
    if (opt.sky_disparity_fraction > 0.0) {
      Random sky_noise(opt.seed, kSkyDisparityStream);
      addSkyDisparity(left, frame, opt, sky_noise, out.disparity);
    }
  }
  if (opt.color) {
    cv::cvtColor(out.left, out.left_color, cv::COLOR_GRAY2BGR);
    cv::cvtColor(out.right, out.right_color, cv::COLOR_GRAY2BGR);
  }
  return out;
}

cv::Mat noisyBuildingProbability(const cv::Mat& building, const ProbabilityNoise& noise)
{
  if (building.empty() || building.type() != CV_8UC1)
    throw InputError("noisyBuildingProbability: the building mask must be a non-empty CV_8UC1 image");
  if (!(noise.contrast >= 0.0 && noise.smooth_sigma >= 0.0 && noise.smooth_scale_px > 0.0 && noise.pixel_sigma >= 0.0))
    throw InputError("noisyBuildingProbability: contrast and sigmas must be >= 0, smooth_scale_px > 0");
  std::mt19937 rng(noise.seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  cv::Mat smooth(building.size(), CV_32FC1);
  for (auto it = smooth.begin<float>(); it != smooth.end<float>(); ++it)
    *it = gauss(rng);
  const double blur_px = noise.smooth_scale_px * building.cols / 500.0;
  cv::GaussianBlur(smooth, smooth, cv::Size(), blur_px, blur_px, cv::BORDER_REFLECT);
  // Blurring white noise shrinks its deviation; rescale the field to the asked one.
  cv::Scalar mean, deviation;
  cv::meanStdDev(smooth, mean, deviation);
  const double gain = deviation[0] > 0.0 ? noise.smooth_sigma / deviation[0] : 0.0;
  cv::Mat probability(building.size(), CV_32FC1);
  for (int v = 0; v < building.rows; ++v)
    for (int u = 0; u < building.cols; ++u) {
      const double sign = building.at<std::uint8_t>(v, u) != 0 ? 1.0 : -1.0;
      const double p =
          0.5 + sign * noise.contrast + gain * (smooth.at<float>(v, u) - mean[0]) + noise.pixel_sigma * gauss(rng);
      probability.at<float>(v, u) = static_cast<float>(std::clamp(p, 0.0, 1.0));
    }
  return probability;
}

}  // namespace facade
