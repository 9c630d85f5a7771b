#pragma once
// Disparity against ground truth (KITTI's sparse LiDAR): shared by test_kitti, which asserts the figures, and
// bench/kitti_report, which writes them to docs/kitti.md.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace facade::test {

constexpr double kBadPixelPx = 3.0;  // KITTI's outlier threshold (D1 also needs 5 % relative error; not used here)

/// Linear-interpolated quantile q in [0, 1] of \p values; NaN when empty.
inline double quantile(std::vector<double> values, double q)
{
  if (values.empty())
    return std::nan("");
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

struct DisparityError
{
  int gt_pixels = 0;  ///< pixels with ground truth
  int covered = 0;    ///< ... of which the estimate has a value
  double median_px = NAN, p90_px = NAN;
  double bad_share = NAN;         ///< share of covered GT pixels with |estimate - GT| > kBadPixelPx
  double density = NAN;           ///< valid estimate pixels / all pixels
  double signed_median_px = NAN;  ///< median of estimate - GT (negative: the estimate reads farther)
  int building_covered = 0;       ///< covered GT pixels on the building mask
  double building_median_px = NAN, building_signed_median_px = NAN;

  double coverage() const { return gt_pixels > 0 ? static_cast<double>(covered) / gt_pixels : 0.0; }
};

/// |estimate - GT| statistics over the pixels where both are finite; \p building (CV_8UC1, non-zero = building, or
/// empty) adds the same on the building pixels. All maps CV_32F in pixels, NaN invalid, of one size.
inline DisparityError disparityError(const cv::Mat& estimate_px, const cv::Mat& gt_px, const cv::Mat& building = {})
{
  DisparityError e;
  std::vector<double> errors, signed_errors, building_errors, building_signed;
  int valid = 0;
  for (int v = 0; v < gt_px.rows; ++v)
    for (int u = 0; u < gt_px.cols; ++u) {
      const float s = estimate_px.at<float>(v, u), g = gt_px.at<float>(v, u);
      valid += std::isfinite(s) ? 1 : 0;
      if (!std::isfinite(g))
        continue;
      ++e.gt_pixels;
      if (!std::isfinite(s))
        continue;
      errors.push_back(std::abs(s - g));
      signed_errors.push_back(s - g);
      if (!building.empty() && building.at<std::uint8_t>(v, u) != 0) {
        building_errors.push_back(std::abs(s - g));
        building_signed.push_back(s - g);
      }
    }
  e.covered = static_cast<int>(errors.size());
  if (!errors.empty())
    e.bad_share =
        static_cast<double>(std::count_if(errors.begin(), errors.end(), [](double x) { return x > kBadPixelPx; })) /
        static_cast<double>(errors.size());
  e.median_px = quantile(errors, 0.5);
  e.p90_px = quantile(errors, 0.9);
  e.signed_median_px = quantile(signed_errors, 0.5);
  e.building_covered = static_cast<int>(building_errors.size());
  e.building_median_px = quantile(building_errors, 0.5);
  e.building_signed_median_px = quantile(building_signed, 0.5);
  e.density = static_cast<double>(valid) / static_cast<double>(estimate_px.total());
  return e;
}

}  // namespace facade::test
