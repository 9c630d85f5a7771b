#pragma once
/// \file plane.h
/// \brief The plane value type and the conversions between its three forms.
///
/// Forms (see docs/frames.md):
/// - disparity plane (Eq. 14): `D(u, v) = a'u + b'v + c'`, D in pixels;
/// - (u,v,-D) plane: unit normal n = (n_u, n_v, n_d) and offset θ with `n·(u, v, -depth_scale·D) + θ = 0`, n_d > 0;
///   this is also the layout of `pcl::ModelCoefficients` and of PCL's plane models on the lifted cloud;
/// - metric plane (needs calibration): unit normal n and distance d > 0 with `n·X = d`, n pointing from the camera
///   towards the plane.

#include <limits>

#include <pcl/ModelCoefficients.h>
#include <Eigen/Core>

#include "facade/calibration.h"

namespace facade {

/// \brief A metric plane `normal·X = distance_m`, normal unit length and pointing away from the camera.
struct MetricPlane
{
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance_m = 0.0;
};

/// \brief A plane in disparity space, `D(u, v) = a'u + b'v + c'` (pixels), convertible to every other form.
///
/// \code
/// facade::Plane p = facade::Plane::fromMetric({n, 8.0}, calib);   // a facade 8 m away
/// double d_px = p.disparityAt(250, 150);
/// Eigen::Vector4d uvd = p.uvdCoefficients(/*depth_scale=*/1.0);  // for pcl::SampleConsensusModelPlane
/// \endcode
class Plane
{
public:
  Plane() = default;
  /// \brief From the disparity-plane coefficients a', b', c' of Eq. 14.
  Plane(double a, double b, double c) : coefficients_(a, b, c) {}

  /// \brief From (n_u, n_v, n_d, θ) with `n·(u, v, -depth_scale·D) + θ = 0`; n need not be unit length.
  /// Throws facade::InputError when n_d is zero (a plane through the optical centre has no disparity form).
  static Plane fromUvdCoefficients(const Eigen::Vector4d& coefficients, double depth_scale);
  /// \brief From a metric plane `n·X = d` and the calibration; throws facade::InputError when d <= 0.
  static Plane fromMetric(const MetricPlane& plane, const StereoCalibration& calibration);

  /// \brief (a', b', c').
  const Eigen::Vector3d& coefficients() const { return coefficients_; }
  double a() const { return coefficients_[0]; }
  double b() const { return coefficients_[1]; }
  double c() const { return coefficients_[2]; }

  /// \brief The plane's disparity at pixel (u, v), in pixels.
  double disparityAt(double u, double v) const { return a() * u + b() * v + c(); }
  /// \brief |D(u,v) - disparity_px|, the disparity residual E_m in pixels.
  double residualPx(double u, double v, double disparity_px) const;

  /// \brief (n_u, n_v, n_d, θ), unit normal with n_d > 0, of the plane in the (u, v, -depth_scale·D) frame.
  Eigen::Vector4d uvdCoefficients(double depth_scale) const;
  /// \brief The unit normal of uvdCoefficients().
  Eigen::Vector3d uvdNormal(double depth_scale) const { return uvdCoefficients(depth_scale).head<3>(); }
  /// \brief The same four values as `pcl::ModelCoefficients`, the form PCL's plane models use.
  pcl::ModelCoefficients toModelCoefficients(double depth_scale) const;

  /// \brief The metric plane. Throws facade::InputError when the plane has no finite metric form (D ≡ 0).
  MetricPlane metric(const StereoCalibration& calibration) const;

private:
  Eigen::Vector3d coefficients_ = Eigen::Vector3d::Zero();
};

/// \brief A plane with what its least-squares fit measured: the one record of a fitted plane that candidates
/// (PlaneCandidate), facades (SegmentedFacade) and planes.json (PlaneRecord) share. It stores only what a fit gives;
/// the derived forms are computed from `plane` when asked, so none can go stale: `plane.uvdNormal(depth_scale)`,
/// `plane.toModelCoefficients(depth_scale)` (PCL's [n_u, n_v, n_d, θ]), `plane.metric(calibration)`.
struct PlaneEstimate
{
  Plane plane;  ///< D = a'u + b'v + c' (pixels)
  /// Covariance of (a', b', c') from the fit (NaN: not measured, or too few pixels)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double residual_rms_px = std::numeric_limits<double>::quiet_NaN();  ///< RMS residual of that fit (NaN: as above)

  /// \brief Whether the fit measured a covariance (every entry finite).
  bool hasCovariance() const { return covariance.allFinite(); }
};

/// \brief The dihedral angle acos(|n1·n2| / (|n1||n2|)) between two plane normals, in degrees (0..90).
double dihedralAngleDeg(const Eigen::Vector3d& n1, const Eigen::Vector3d& n2);

/// \brief Squared Mahalanobis distance of \p other's (a', b', c') from \p estimate's under \p covariance, the 3×3
/// covariance of the estimate's (a', b', c'). Returns +inf when the covariance is singular.
double mahalanobisSquared(const Plane& estimate, const Eigen::Matrix3d& covariance, const Plane& other);

}  // namespace facade
