// BmaFeatures' per-pixel maps: integral images, Haar sums, Eq. 8's gradients, Gabor responses, heights and the
// windowed plane fits (private to libfacade; bma_frame_data.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "bma_frame_data.h"
#include "facade/errors.h"

namespace facade::detail {

/// Eq. 8 sampled on [-3σ, 3σ], as a correlation kernel scaled so that a ramp of slope a gives exactly a.
cv::Mat gaussianDerivativeKernel(double sigma)
{
  const int half = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  cv::Mat kernel(1, 2 * half + 1, CV_32F);
  double moment = 0.0;
  std::vector<double> taps(2 * half + 1);
  for (int i = -half; i <= half; ++i) {
    // -dG/dx at -i: correlation at offset i weighs f(u + i) by this, so a rising ramp gives a positive response.
    taps[i + half] = i / (std::sqrt(2.0 * kPi) * sigma * sigma * sigma) * std::exp(-0.5 * i * i / (sigma * sigma));
    moment += i * taps[i + half];
  }
  for (int i = 0; i < 2 * half + 1; ++i)
    kernel.at<float>(0, i) = static_cast<float>(taps[i] / moment);
  return kernel;
}

void requireIntegral(detail::BmaFrameData& d, int which)
{
  if (!d.integral[which].empty())
    return;
  if (which == kIntensity)
    cv::integral(d.gray, d.integral[which], CV_64F);
  else
    cv::integral(d.statistic, d.integral[which], CV_64F);
}

void requirePixelMaps(detail::BmaFrameData& d)
{
  if (!d.pixel_maps.empty())
    return;
  d.pixel_maps.resize(kPixelMapCount);
  d.pixel_maps[kPixelDisparity] = d.statistic;
  const cv::Mat kernel = gaussianDerivativeKernel(d.options.gradient_sigma_px);
  cv::filter2D(d.statistic, d.pixel_maps[kPixelGradX], CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  cv::filter2D(d.statistic, d.pixel_maps[kPixelGradY], CV_32F, kernel.t(), cv::Point(-1, -1), 0.0,
               cv::BORDER_REPLICATE);
  cv::cartToPolar(d.pixel_maps[kPixelGradX], d.pixel_maps[kPixelGradY], d.pixel_maps[kPixelGradMagnitude],
                  d.pixel_maps[kPixelGradAngle], false);
  const cv::Mat laplacian = (cv::Mat_<float>(3, 3) << 0, 1, 0, 1, -4, 1, 0, 1, 0);
  cv::filter2D(d.statistic, d.pixel_maps[kPixelLaplacian], CV_32F, laplacian, cv::Point(-1, -1), 0.0,
               cv::BORDER_REPLICATE);
}

void requireGabor(detail::BmaFrameData& d)
{
  if (!d.gabor.empty())
    return;
  const int n = d.options.gabor_orientations;
  const double lambda = d.options.gabor_wavelength_px;
  const double sigma = 0.5 * lambda;
  const int half = static_cast<int>(std::ceil(2.0 * sigma));
  cv::Mat gray;
  d.gray.convertTo(gray, CV_32F);
  d.gabor.resize(n);
  for (int o = 0; o < n; ++o) {
    cv::Mat kernel =
        cv::getGaborKernel(cv::Size(2 * half + 1, 2 * half + 1), sigma, o * kPi / n, lambda, 0.5, 0.0, CV_32F);
    kernel -= cv::mean(kernel)[0];  // no response to flat regions
    cv::filter2D(gray, d.gabor[o], CV_32F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT_101);
    d.gabor[o] = cv::abs(d.gabor[o]);
  }
  d.gabor_strongest.create(d.gray.size(), CV_8UC1);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      int best = 0;
      for (int o = 1; o < n; ++o)
        if (d.gabor[o].at<float>(v, u) > d.gabor[best].at<float>(v, u))
          best = o;
      d.gabor_strongest.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(best);
    }
}

std::array<cv::Mat, 4> textureProducts(const detail::BmaFrameData& d)
{
  cv::Mat gx, gy;
  cv::Sobel(d.gray, gx, CV_32F, 1, 0, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(d.gray, gy, CV_32F, 0, 1, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
  std::array<cv::Mat, 4> out{gx.mul(gx), gy.mul(gy), gx.mul(gy), cv::Mat(d.gray.size(), CV_32F)};
  // |∇I|² cos 4θ = ((g_x² - g_y²)² - 4 g_x² g_y²) / |∇I|², θ the gradient's angle.
  for (int v = 0; v < d.height; ++v) {
    const float *a = out[0].ptr<float>(v), *b = out[1].ptr<float>(v), *c = out[2].ptr<float>(v);
    float* o = out[3].ptr<float>(v);
    for (int u = 0; u < d.width; ++u) {
      const float w = a[u] + b[u];
      o[u] = w > 0.0f ? ((a[u] - b[u]) * (a[u] - b[u]) - 4.0f * c[u] * c[u]) / w : 0.0f;
    }
  }
  return out;
}

void smoothTexture(const std::array<cv::Mat, 4>& products, double sigma, std::array<cv::Mat, 4>& smoothed)
{
  const int side = 2 * static_cast<int>(std::ceil(3.0 * sigma)) + 1;
  for (int i = 0; i < 4; ++i)
    cv::GaussianBlur(products[i], smoothed[i], cv::Size(side, side), sigma, sigma, cv::BORDER_REFLECT_101);
}

/// The least-squares disparity plane D = a u + b v + c of pixels given by their sums (n, Σu, Σv, ΣD, Σu², Σuv, Σv²,
/// ΣuD, ΣvD, ΣD², in that order), centred; false when they do not determine one.
bool solvePlaneSums(const double* s, double& a, double& b, double& c, double& rms)
{
  const double n = s[0];
  if (n < kMinPlanePixels)
    return false;
  const double mu = s[1] / n, mv = s[2] / n, md = s[3] / n;
  const double uu = s[4] / n - mu * mu, uv = s[5] / n - mu * mv, vv = s[6] / n - mv * mv;
  const double ud = s[7] / n - mu * md, vd = s[8] / n - mv * md, dd = s[9] / n - md * md;
  const double det = uu * vv - uv * uv;
  if (!(det > 1e-9 * std::max(1.0, uu * vv)))
    return false;
  a = (ud * vv - vd * uv) / det;
  b = (vd * uu - ud * uv) / det;
  c = md - a * mu - b * mv;
  rms = std::sqrt(std::max(0.0, dd - a * ud - b * vd));
  return true;
}

/// The tilt from vertical (degrees) of the disparity plane (a, b, c) in the frame's geometry; kNoPlane when it has
/// no metric form.
float planeTiltDeg(const SceneGeometry& g, double a, double b, double c)
{
  // The metric normal lies along (f a, f b, c + a cx + b cy) (docs/frames.md).
  const Eigen::Vector3d w(g.calibration.focal_px * a, g.calibration.focal_px * b,
                          c + a * g.calibration.cx_px + b * g.calibration.cy_px);
  const double tilt = g.ground.tiltFromVerticalDeg(w);
  return std::isfinite(tilt) ? static_cast<float>(tilt) : kNoPlane;
}

void requireHeight(detail::BmaFrameData& d)
{
  if (!d.height_m.empty())
    return;
  const SceneGeometry& g = *d.geometry;
  const double fb = g.calibration.focalBaseline();
  d.height_m.create(d.gray.size(), CV_32FC1);
  for (int v = 0; v < d.height_m.rows; ++v) {
    const float* s = d.statistic.ptr<float>(v);
    float* h = d.height_m.ptr<float>(v);
    for (int u = 0; u < d.height_m.cols; ++u) {
      if (!(s[u] > 0.0f)) {
        h[u] = kNoHeightM;
        continue;
      }
      const double z = fb / s[u];
      const Eigen::Vector3d x((u - g.calibration.cx_px) * z / g.calibration.focal_px,
                              (v - g.calibration.cy_px) * z / g.calibration.focal_px, z);
      h[u] = static_cast<float>(g.ground.heightOf(x));
    }
  }
}

/// The per-pixel geometry maps: height, then for each window its plane fit's RMS residual and tilt.
void requireGeometryMaps(detail::BmaFrameData& d)
{
  if (!d.geometry_maps.empty())
    return;
  requireHeight(d);
  d.geometry_maps.push_back(d.height_m);
  // Integral images of the ten plane-fit sums over the valid pixels, in coordinates centred on the frame.
  const double cu = 0.5 * d.width, cv = 0.5 * d.height;
  cv::Mat sums[10];
  for (cv::Mat& m : sums)
    m = cv::Mat::zeros(d.gray.size(), CV_64FC1);
  for (int v = 0; v < d.height_m.rows; ++v) {
    const float* s = d.statistic.ptr<float>(v);
    for (int u = 0; u < d.width; ++u) {
      if (!(s[u] > 0.0f))
        continue;
      const double x = u - cu, y = v - cv, z = s[u];
      const double values[10] = {1.0, x, y, z, x * x, x * y, y * y, x * z, y * z, z * z};
      for (int k = 0; k < 10; ++k)
        sums[k].at<double>(v, u) = values[k];
    }
  }
  cv::Mat integrals[10];
  for (int k = 0; k < 10; ++k)
    cv::integral(sums[k], integrals[k], CV_64F);
  for (const int window : d.options.geometry_windows_px) {
    cv::Mat rms(d.gray.size(), CV_32FC1, cv::Scalar(kNoPlane)), tilt(d.gray.size(), CV_32FC1, cv::Scalar(kNoPlane));
    const int half = window / 2;
    for (int v = 0; v < d.height_m.rows; ++v) {
      const int y0 = std::max(0, v - half), y1 = std::min(d.height_m.rows, v + half + 1);
      const float* s = d.statistic.ptr<float>(v);
      for (int u = 0; u < d.width; ++u) {
        if (!(s[u] > 0.0f))
          continue;
        const int x0 = std::max(0, u - half), x1 = std::min(d.width, u + half + 1);
        double w[10];
        for (int k = 0; k < 10; ++k)
          w[k] = integrals[k].at<double>(y1, x1) - integrals[k].at<double>(y0, x1) - integrals[k].at<double>(y1, x0) +
                 integrals[k].at<double>(y0, x0);
        double a = 0.0, b = 0.0, c = 0.0, r = 0.0;
        if (!solvePlaneSums(w, a, b, c, r))
          continue;
        rms.at<float>(v, u) = static_cast<float>(r);
        // Back from frame-centred coordinates: D = a (u - cu) + b (v - cv) + c.
        tilt.at<float>(v, u) = planeTiltDeg(*d.geometry, a, b, c - a * cu - b * cv);
      }
    }
    d.geometry_maps.push_back(rms);
    d.geometry_maps.push_back(tilt);
  }
}

}  // namespace facade::detail
