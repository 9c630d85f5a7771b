#pragma once
/// \file plane_fit.h
/// \brief Least-squares disparity planes D = a'u + b'v + c' from running sums, with their covariance.

#include <cstddef>

#include <Eigen/Core>

#include "facade/plane.h"

namespace facade {

/// \brief Accumulates pixels (u, v, D) and solves the least-squares plane of D over them. Add pixels one by one or a
/// row run at a time; the sums are centred when solving, so pixel coordinates in the thousands stay accurate.
///
/// \code
/// facade::PlaneFit fit;
/// for (const auto& [u, v, d] : pixels) fit.add(u, v, d);
/// facade::Plane plane; Eigen::Matrix3d covariance; double rms_px = 0.0;
/// if (fit.solve(plane, covariance, rms_px)) use(plane);
/// \endcode
class PlaneFit
{
public:
  void add(double u, double v, double d);
  /// \brief The pixels u = step·x, x in [x0, x1), of row v, with disparities d[0 .. x1 - x0). The sums over u
  /// follow in closed form; only those with d run over the pixels.
  void addRun(int x0, int x1, double step, double v, const float* d);

  std::size_t count() const { return n_; }
  /// \brief Adds \p other's pixels: the fit of the union of both sets.
  void merge(const PlaneFit& other);

  /// \brief The plane, the covariance of (a', b', c') (residual variance times the inverse normal matrix) and the
  /// RMS residual in pixels. False, leaving the outputs alone, when the pixels do not determine a plane (fewer than
  /// 4, or collinear in the image).
  bool solve(Plane& plane, Eigen::Matrix3d& covariance, double& rms_px) const;
  /// \brief The plane alone.
  bool solve(Plane& plane) const;

private:
  std::size_t n_ = 0;
  double su_ = 0, sv_ = 0, sd_ = 0, suu_ = 0, suv_ = 0, svv_ = 0, sud_ = 0, svd_ = 0, sdd_ = 0;
};

}  // namespace facade
