#include "facade/ground_plane.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "facade/errors.h"
#include "facade/plane.h"
#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"

namespace facade {

namespace {

constexpr double kRadPerDeg = M_PI / 180.0;
// A ground candidate is scored on every kScoreStride-th candidate pixel; the winner on all of them.
constexpr std::size_t kScoreStride = 4;

struct Pixel
{
  float u, v, d;
};

/// The metric plane of a disparity plane if it could be the ground: normal within max_tilt of -up, camera height in
/// range. Returns the camera's height along up, or a negative value when it cannot.
double groundHeight(const Plane& plane, const StereoCalibration& calibration, const Eigen::Vector3d& up,
                    double max_tilt_deg, double min_height_m, double max_height_m, Eigen::Vector3d* normal = nullptr)
{
  MetricPlane metric;
  try {
    metric = plane.metric(calibration);
  } catch (const InputError&) {
    return -1.0;
  }
  const double cosine = metric.normal.dot(-up);  // the ground's normal points from the camera down to it
  if (!(cosine >= std::cos(max_tilt_deg * kRadPerDeg)))
    return -1.0;
  const double height = metric.distance_m / cosine;
  if (!(height >= min_height_m && height <= max_height_m))
    return -1.0;
  if (normal)
    *normal = metric.normal;
  return height;
}

}  // namespace

double GroundPlane::tiltFromVerticalDeg(const Eigen::Vector3d& normal) const
{
  const double n = normal.norm();
  if (!(n > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  return std::asin(std::min(1.0, std::abs(normal.dot(up)) / n)) / kRadPerDeg;
}

void GroundPlaneEstimator::Options::validate() const
{
  const auto bad = [](const std::string& field) {
    throw InputError("GroundPlaneEstimator::Options: " + field);
  };
  if (!(max_tilt_deg > 0.0 && max_tilt_deg < 90.0) || !(max_tilt_given_up_deg > 0.0 && max_tilt_given_up_deg < 90.0))
    bad("max_tilt_deg and max_tilt_given_up_deg must be in (0, 90)");
  if (!(min_camera_height_m > 0.0 && max_camera_height_m > min_camera_height_m))
    bad("camera heights must satisfy 0 < min_camera_height_m < max_camera_height_m");
  if (!(inlier_px > 0.0) || !(max_depth_m > 0.0))
    bad("inlier_px and max_depth_m must be positive");
  if (iterations < 1 || stride_px < 1)
    bad("iterations and stride_px must be at least 1");
  if (!(min_inlier_share >= 0.0 && min_inlier_share <= 1.0))
    bad("min_inlier_share must be in [0, 1]");
  if (!(fallback_camera_height_m > 0.0) || !std::isfinite(fallback_camera_height_m))
    bad("fallback_camera_height_m must be positive");
}

GroundPlane GroundPlaneEstimator::estimate(const cv::Mat& disparity_px, const StereoCalibration& calibration,
                                           const std::optional<Eigen::Vector3d>& up) const
{
  options_.validate();
  calibration.validate("GroundPlaneEstimator: calibration");
  if (disparity_px.empty() || disparity_px.type() != CV_32FC1)
    throw InputError("GroundPlaneEstimator: the disparity map must be a non-empty CV_32FC1 map (pixels, NaN invalid)");
  if (up && !(up->allFinite() && up->norm() > 0.0))
    throw InputError("GroundPlaneEstimator: the up direction must be a finite, non-zero vector");

  GroundPlane ground;
  if (up)
    ground.up = up->normalized();
  ground.camera_height_m = options_.fallback_camera_height_m;
  const double max_tilt = up ? options_.max_tilt_given_up_deg : options_.max_tilt_deg;

  // The lower image: below the principal point's row, where a level camera sees the ground.
  const double min_disparity = calibration.focalBaseline() / options_.max_depth_m;
  const int first_row = std::clamp(static_cast<int>(std::ceil(calibration.cy_px)), 0, disparity_px.rows);
  std::vector<Pixel> pixels;
  std::size_t lower_pixels = 0;
  for (int v = first_row; v < disparity_px.rows; v += options_.stride_px) {
    const float* row = disparity_px.ptr<float>(v);
    for (int u = 0; u < disparity_px.cols; u += options_.stride_px) {
      ++lower_pixels;
      if (isValidDisparity(row[u]) && row[u] >= min_disparity)
        pixels.push_back({static_cast<float>(u), static_cast<float>(v), row[u]});
    }
  }
  const auto needed = static_cast<std::size_t>(std::ceil(options_.min_inlier_share * static_cast<double>(lower_pixels)));
  if (pixels.size() < std::max<std::size_t>(3, needed))
    return ground;

  const auto inliersOf = [&](const Plane& plane, std::size_t stride) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < pixels.size(); i += stride)
      count += plane.residualPx(pixels[i].u, pixels[i].v, pixels[i].d) < options_.inlier_px;
    return count;
  };
  std::mt19937 rng(options_.seed);
  std::uniform_int_distribution<std::size_t> pick(0, pixels.size() - 1);
  Plane best;
  std::size_t best_score = 0;
  for (int it = 0; it < options_.iterations; ++it) {
    const Pixel& p = pixels[pick(rng)];
    const Pixel& q = pixels[pick(rng)];
    const Pixel& r = pixels[pick(rng)];
    Eigen::Matrix3d a;
    a << p.u, p.v, 1.0, q.u, q.v, 1.0, r.u, r.v, 1.0;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(a);
    if (!lu.isInvertible())
      continue;
    const Eigen::Vector3d abc = lu.solve(Eigen::Vector3d(p.d, q.d, r.d));
    const Plane plane(abc[0], abc[1], abc[2]);
    if (groundHeight(plane, calibration, ground.up, max_tilt, options_.min_camera_height_m,
                     options_.max_camera_height_m) < 0.0)
      continue;
    const std::size_t score = inliersOf(plane, kScoreStride);
    if (score > best_score) {
      best_score = score;
      best = plane;
    }
  }
  if (best_score == 0)
    return ground;
  // Least squares on the winner's inliers, twice (the refit can gather a few more).
  Plane fitted = best;
  for (int round = 0; round < 2; ++round) {
    PlaneFit fit;
    for (const Pixel& p : pixels)
      if (fitted.residualPx(p.u, p.v, p.d) < options_.inlier_px)
        fit.add(p.u, p.v, p.d);
    Plane refit;
    if (!fit.solve(refit))
      break;
    fitted = refit;
  }
  const std::size_t inliers = inliersOf(fitted, 1);
  Eigen::Vector3d normal;
  const double height = groundHeight(fitted, calibration, ground.up, max_tilt, options_.min_camera_height_m,
                                     options_.max_camera_height_m, &normal);
  if (inliers < needed || height < 0.0)
    return ground;
  ground.fitted = true;
  ground.inliers = inliers;
  if (!up) {
    ground.up = -normal;
    ground.camera_height_m = fitted.metric(calibration).distance_m;
  } else {
    ground.camera_height_m = height;
  }
  return ground;
}

SceneGeometry estimateSceneGeometry(const cv::Mat& disparity_px, const StereoCalibration& calibration,
                                    const std::optional<Eigen::Vector3d>& up, const GroundPlaneEstimator::Options& options)
{
  return SceneGeometry{calibration, GroundPlaneEstimator(options).estimate(disparity_px, calibration, up)};
}

}  // namespace facade
