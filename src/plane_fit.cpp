#include "facade/plane_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace facade {

void PlaneFit::addRun(int x0, int x1, double step, double v, const float* d)
{
  double sum_d = 0.0, sum_xd = 0.0, sum_dd = 0.0;
  for (int x = x0; x < x1; ++x) {
    const double value = d[x - x0];
    sum_d += value;
    sum_xd += x * value;
    sum_dd += value * value;
  }
  const double count = x1 - x0;
  const auto squares = [](double m) { return m * (m + 1.0) * (2.0 * m + 1.0) / 6.0; };  // Σ_{x=0}^{m} x²
  const double sum_x = 0.5 * (x0 + x1 - 1.0) * count;
  const double sum_xx = squares(x1 - 1.0) - squares(x0 - 1.0);
  n_ += static_cast<std::size_t>(x1 - x0);
  su_ += step * sum_x, sv_ += v * count, sd_ += sum_d;
  suu_ += step * step * sum_xx, suv_ += v * step * sum_x, svv_ += v * v * count;
  sud_ += step * sum_xd, svd_ += v * sum_d, sdd_ += sum_dd;
}

void PlaneFit::merge(const PlaneFit& other)
{
  n_ += other.n_;
  su_ += other.su_, sv_ += other.sv_, sd_ += other.sd_;
  suu_ += other.suu_, suv_ += other.suv_, svv_ += other.svv_;
  sud_ += other.sud_, svd_ += other.svd_, sdd_ += other.sdd_;
}

void PlaneFit::addColumn(double u, const ColumnSums& column)
{
  const double n = static_cast<double>(column.n);
  n_ += column.n;
  su_ += u * n, sv_ += column.sv, sd_ += column.sd;
  suu_ += u * u * n, suv_ += u * column.sv, svv_ += column.svv;
  sud_ += u * column.sd, svd_ += column.svd, sdd_ += column.sdd;
}

bool PlaneFit::solveCentred(Eigen::Vector2d& ab, Eigen::Matrix2d& inverse, Eigen::Vector3d& mean, double& rss) const
{
  if (n_ < 4)
    return false;
  const double n = static_cast<double>(n_);
  const double mu = su_ / n, mv = sv_ / n, md = sd_ / n;
  // Centred normal equations for (a', b'); c' follows from the means.
  Eigen::Matrix2d m;
  m << suu_ - n * mu * mu, suv_ - n * mu * mv, suv_ - n * mu * mv, svv_ - n * mv * mv;
  const Eigen::Vector2d rhs(sud_ - n * mu * md, svd_ - n * mv * md);
  const double det = m.determinant();
  if (!(det > 1e-9 * std::max(1.0, m.trace() * m.trace())))
    return false;
  inverse = m.inverse();
  ab = inverse * rhs;
  mean = Eigen::Vector3d(mu, mv, md);
  rss = std::max(0.0, (sdd_ - n * md * md) - ab.dot(rhs));
  return true;
}

bool PlaneFit::solve(Plane& plane, Eigen::Matrix3d& covariance, double& rms_px) const
{
  Eigen::Vector2d ab;
  Eigen::Matrix2d m_inv;
  Eigen::Vector3d mean;
  double rss = 0.0;
  if (!solveCentred(ab, m_inv, mean, rss))
    return false;
  const double n = static_cast<double>(n_);
  const double mu = mean[0], mv = mean[1];
  const double c = mean[2] - ab[0] * mu - ab[1] * mv;
  plane = Plane(ab[0], ab[1], c);
  rms_px = std::sqrt(rss / n);
  const double sigma2 = rss / std::max(1.0, n - 3.0);
  // Cov(a, b) = σ² M⁻¹, Var(mean D) = σ²/n, and c' = D̄ - a'ū - b'v̄.
  Eigen::Matrix3d centred = Eigen::Matrix3d::Zero();
  centred.topLeftCorner<2, 2>() = sigma2 * m_inv;
  centred(2, 2) = sigma2 / n;
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity();
  jacobian(2, 0) = -mu;
  jacobian(2, 1) = -mv;
  covariance = jacobian * centred * jacobian.transpose();
  return true;
}

double PlaneFit::residualSumOfSquares() const
{
  Eigen::Vector2d ab;
  Eigen::Matrix2d inverse;
  Eigen::Vector3d mean;
  double rss = 0.0;
  return solveCentred(ab, inverse, mean, rss) ? rss : std::numeric_limits<double>::infinity();
}

namespace {

/// (P - 2kφ(k)) / P: the variance of a standard normal cut to |r| < k, over 1.
double bandVarianceRatio(double k)
{
  const double inside = std::erf(k / std::sqrt(2.0));
  const double density = std::exp(-0.5 * k * k) / std::sqrt(2.0 * M_PI);
  return (inside - 2.0 * k * density) / inside;
}

// The narrowest band, in noise σ, that the factor is computed for: below it s tells nothing more about σ (the spread
// in the band is within 3.3 % of a uniform one) and the factor, 154 there and rising as 9/k⁴, says only that the
// fit is unreliable.
constexpr double kMinBandSigmas = 0.5;
constexpr double kMaxBandSigmas = 8.0;  // beyond it the band cuts off less than 1e-14 of the noise: factor 1

}  // namespace

double bandLimitedCovarianceFactor(double rms_px, double band_px)
{
  if (!(band_px > 0.0) || !std::isfinite(band_px) || !(rms_px >= 0.0))
    return 1.0;
  // s²/t² = ratio(k)/k² falls from 1/3 (k → 0) to 0 (k → ∞): bisection on k.
  const double target = (rms_px / band_px) * (rms_px / band_px);
  const auto spread = [](double k) { return bandVarianceRatio(k) / (k * k); };
  if (target >= spread(kMinBandSigmas)) {
    const double g = bandVarianceRatio(kMinBandSigmas);
    return 1.0 / (g * g);
  }
  if (target <= spread(kMaxBandSigmas))
    return 1.0;
  double low = kMinBandSigmas, high = kMaxBandSigmas;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (low + high);
    (spread(mid) > target ? low : high) = mid;
  }
  const double g = bandVarianceRatio(0.5 * (low + high));
  return 1.0 / (g * g);
}

bool PlaneFit::solve(Plane& plane) const
{
  Eigen::Matrix3d covariance;
  double rms_px = 0.0;
  return solve(plane, covariance, rms_px);
}

}  // namespace facade
