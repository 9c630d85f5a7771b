#include "facade/plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/LU>

#include "facade/errors.h"

namespace facade {

namespace {

void requireDepthScale(double depth_scale)
{
  if (!(depth_scale > 0.0) || !std::isfinite(depth_scale))
    throw InputError("depth_scale must be finite and > 0 (got " + std::to_string(depth_scale) + ")");
}

}  // namespace

Plane Plane::fromUvdCoefficients(const Eigen::Vector4d& coefficients, double depth_scale)
{
  requireDepthScale(depth_scale);
  // n·(u, v, -k·D) + θ = 0  ⇔  D = (n_u u + n_v v + θ) / (k n_d)
  const double denominator = depth_scale * coefficients[2];
  if (!std::isfinite(denominator) || std::abs(denominator) < std::numeric_limits<double>::min() ||
      !coefficients.allFinite())
    throw InputError(
        "plane coefficients: n_d is zero or not finite; a plane through the optical centre has no "
        "disparity form");
  return {coefficients[0] / denominator, coefficients[1] / denominator, coefficients[3] / denominator};
}

Plane Plane::fromMetric(const MetricPlane& plane, const StereoCalibration& calibration)
{
  calibration.validate();
  const double norm = plane.normal.norm();
  if (!(plane.distance_m > 0.0) || !std::isfinite(plane.distance_m) || !(norm > 0.0) || !std::isfinite(norm))
    throw InputError(
        "metric plane: need a finite non-zero normal and distance > 0 (a plane through the camera has "
        "no disparity form)");
  // n·X = d with X = Z((u-cx)/f, (v-cy)/f, 1) and Z = fB/D gives w·(u, v, 1)-terms below, w = n fB / d.
  const Eigen::Vector3d w = plane.normal / norm * calibration.focalBaseline() / plane.distance_m;
  const double a = w.x() / calibration.focal_px;
  const double b = w.y() / calibration.focal_px;
  return {a, b, w.z() - a * calibration.cx_px - b * calibration.cy_px};
}

double Plane::residualPx(double u, double v, double disparity_px) const
{
  return std::abs(disparityAt(u, v) - disparity_px);
}

Eigen::Vector4d Plane::uvdCoefficients(double depth_scale) const
{
  requireDepthScale(depth_scale);
  // a u + b v - D + c = 0 with D = -z/k  ⇒  (a, b, 1/k)·(u, v, z) + c = 0
  Eigen::Vector4d coefficients(a(), b(), 1.0 / depth_scale, c());
  return coefficients / coefficients.head<3>().norm();
}

pcl::ModelCoefficients Plane::toModelCoefficients(double depth_scale) const
{
  const Eigen::Vector4d uvd = uvdCoefficients(depth_scale);
  pcl::ModelCoefficients model;
  model.values = {static_cast<float>(uvd[0]), static_cast<float>(uvd[1]), static_cast<float>(uvd[2]),
                  static_cast<float>(uvd[3])};
  return model;
}

MetricPlane Plane::metric(const StereoCalibration& calibration) const
{
  calibration.validate();
  const Eigen::Vector3d w(calibration.focal_px * a(), calibration.focal_px * b(),
                          c() + a() * calibration.cx_px + b() * calibration.cy_px);
  const double norm = w.norm();
  if (!(norm > 0.0) || !std::isfinite(norm))
    throw InputError("disparity plane (0, 0, 0) lies at infinity: it has no metric form");
  return {w / norm, calibration.focalBaseline() / norm};
}

double dihedralAngleDeg(const Eigen::Vector3d& n1, const Eigen::Vector3d& n2)
{
  const double denominator = n1.norm() * n2.norm();
  if (!(denominator > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  const double cosine = std::min(1.0, std::abs(n1.dot(n2)) / denominator);
  return std::acos(cosine) * 180.0 / M_PI;
}

double mahalanobisSquared(const Plane& estimate, const Eigen::Matrix3d& covariance, const Plane& other)
{
  const Eigen::Vector3d delta = other.coefficients() - estimate.coefficients();
  Eigen::FullPivLU<Eigen::Matrix3d> lu(covariance);
  if (!lu.isInvertible())
    return std::numeric_limits<double>::infinity();
  return delta.dot(lu.solve(delta));
}

}  // namespace facade
