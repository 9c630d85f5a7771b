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
  /// \brief The sums over the pixels of one image column that a fit needs: their count, Σv, Σv², ΣD, ΣvD and ΣD².
  /// Column by column, a fit of many pixels costs a few additions per pixel (addColumn()).
  struct ColumnSums
  {
    std::size_t n = 0;
    double sv = 0, svv = 0, sd = 0, svd = 0, sdd = 0;
    void add(double v, double d)
    {
      ++n;
      sv += v, svv += v * v;
      sd += d, svd += v * d, sdd += d * d;
    }
  };

  void add(double u, double v, double d)
  {
    ++n_;
    su_ += u, sv_ += v, sd_ += d;
    suu_ += u * u, suv_ += u * v, svv_ += v * v;
    sud_ += u * d, svd_ += v * d, sdd_ += d * d;
  }
  /// \brief \p pixels pixels all at (u, v, d): a block of pixels by its mean, the fit then that of the blocks'
  /// means weighted by their pixels (noise that is independent from pixel to pixel averages out of the residual;
  /// noise correlated over the block does not).
  void addMean(double u, double v, double d, std::size_t pixels)
  {
    const double w = static_cast<double>(pixels);
    n_ += pixels;
    su_ += w * u, sv_ += w * v, sd_ += w * d;
    suu_ += w * u * u, suv_ += w * u * v, svv_ += w * v * v;
    sud_ += w * u * d, svd_ += w * v * d, sdd_ += w * d * d;
  }
  /// \brief The pixels u = step·x, x in [x0, x1), of row v, with disparities d[0 .. x1 - x0). The sums over u
  /// follow in closed form; only those with d run over the pixels.
  void addRun(int x0, int x1, double step, double v, const float* d);

  /// \brief The pixels of column u whose sums are \p column; the sums over u follow from them.
  void addColumn(double u, const ColumnSums& column);
  std::size_t count() const { return n_; }
  /// \brief Adds \p other's pixels: the fit of the union of both sets.
  void merge(const PlaneFit& other);

  /// \brief The plane, the covariance of (a', b', c') (residual variance times the inverse normal matrix) and the
  /// RMS residual in pixels. False, leaving the outputs alone, when the pixels do not determine a plane (fewer than
  /// 4, or collinear in the image).
  bool solve(Plane& plane, Eigen::Matrix3d& covariance, double& rms_px) const;
  /// \brief The plane alone.
  bool solve(Plane& plane) const;
  /// \brief The residual sum of squares of the least-squares plane, in pixels²; infinity when solve() would fail.
  /// Cheaper than solve(), for F tests that compare fits.
  double residualSumOfSquares() const;

private:
  /// The centred normal equations' solution: (a', b'), the inverse normal matrix, the means and the RSS.
  bool solveCentred(Eigen::Vector2d& ab, Eigen::Matrix2d& inverse, Eigen::Vector3d& mean, double& rss) const;

  std::size_t n_ = 0;
  double su_ = 0, sv_ = 0, sd_ = 0, suu_ = 0, suv_ = 0, svv_ = 0, sud_ = 0, svd_ = 0, sdd_ = 0;
};

/// \brief The factor by which a least-squares covariance understates the spread of a plane fitted to the pixels
/// within \p band_px of itself, given the fit's RMS residual \p rms_px over those pixels.
///
/// Such a fit (a candidate's support is every pixel within the inlier threshold of its plane, and the plane is the
/// fit of its support) is the fixed point of an M-estimator with ψ(r) = r·[|r| < t]. Under Gaussian noise σ, with
/// k = t/σ, P = P(|r| < t) and φ the standard normal density, its covariance is σ²·P / (P - 2kφ(k)) times the
/// inverse normal matrix of the pixels in the band, while the plain least-squares covariance uses the residual
/// variance of those pixels, s² = σ²·(P - 2kφ(k)) / P, which the band cuts short. The ratio is
/// (P / (P - 2kφ(k)))²: 1.06 at k = 3, 1.7 at k = 2, 5.6 at k = 1.25. σ is found from s and t by solving
/// s² / t² = (P - 2kφ(k)) / (P·k²) for k. Returns 1 when \p band_px is not finite or not above 0 (no band), and at
/// most the factor at k = 0.5, 154: s is then within 3.3 % of t/√3, the spread of a uniform residual, so the noise
/// is much wider than the band and s cannot tell how much.
double bandLimitedCovarianceFactor(double rms_px, double band_px);

}  // namespace facade
