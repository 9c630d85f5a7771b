#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>

#include "facade/stereo.h"
#include "synthetic_common.h"

namespace facade {
namespace synthetic {
namespace {

using Options = SyntheticSceneGenerator::Options;

constexpr double kOcclusionDepthTolerance = 0.02;  // relative: what the right view may see nearer and still count

/// Whether the left pixel's surface point is the nearest surface where it projects in the right view.
bool visibleInRight(const View& left, const View& right, const FrameGeometry& frame, int u, int v)
{
  const auto i = static_cast<std::size_t>(v * frame.width + u);
  const double depth = left.depth[i];
  const double u_right = u - frame.calibration.focalBaseline() / depth;
  const int lo = static_cast<int>(std::floor(u_right));
  for (int ur = lo; ur <= lo + 1; ++ur) {
    if (ur < 0 || ur >= frame.width)
      continue;
    const auto j = static_cast<std::size_t>(v * frame.width + ur);
    // Every primitive is convex (up to the leaves' relief), so it cannot hide itself; otherwise compare depths.
    if (right.surface[j] == left.surface[i] || right.depth[j] >= depth * (1.0 - kOcclusionDepthTolerance))
      return true;
  }
  return false;
}

}  // namespace

int defaultBorderPx(int width)
{
  return StereoMatcher::Options().searchedDisparities(width);
}

namespace {

double noiseSigmaPx(const Options& opt, double depth_m)
{
  const double t = std::clamp((depth_m - opt.min_distance_m) / (opt.max_distance_m - opt.min_distance_m), 0.0, 1.0);
  return opt.noise_px + (opt.noise_px_far - opt.noise_px) * t;
}

}  // namespace

cv::Mat simulateCamera(const View& left, const View& right, const FrameGeometry& frame, const Options& opt, Random& rng)
{
  const int border = opt.invalid_left_border_px < 0 ? defaultBorderPx(frame.width) : opt.invalid_left_border_px;
  const double fb = frame.calibration.focalBaseline();
  cv::Mat disparity(frame.height, frame.width, CV_32FC1);
  for (int v = 0; v < frame.height; ++v) {
    auto* row = disparity.ptr<float>(v);
    for (int u = 0; u < frame.width; ++u) {
      const auto i = static_cast<std::size_t>(v * frame.width + u);
      const double depth = left.depth[i];
      if (!std::isfinite(depth)) {
        row[u] = kInvalidDisparity;
        continue;
      }
      // Draw for every surface pixel, so dropout settings never shift the noise of the others.
      double d = fb / depth + noiseSigmaPx(opt, depth) * rng.normal();
      if (opt.quantisation_px > 0.0)
        d = std::round(d / opt.quantisation_px) * opt.quantisation_px;
      const bool dropped = opt.dropouts && (u < border || depth > opt.max_range_m || left.blank[i] ||
                                            !visibleInRight(left, right, frame, u, v));
      row[u] = (dropped || d <= 0.0) ? kInvalidDisparity : static_cast<float>(d);
    }
  }
  return disparity;
}

FrameGeometry outputFrame(const Options& o)
{
  FrameGeometry frame;
  const double sx = o.width / o.reference_width_px, sy = o.height / o.reference_height_px;
  frame.calibration = {o.focal_px * sx, o.baseline_m, o.cx_px * sx, o.cy_px * sy};
  frame.width = o.width;
  frame.height = o.height;
  return frame;
}

void addSkyDisparity(const View& left, const FrameGeometry& frame, const Options& opt, Random& rng, cv::Mat& disparity)
{
  // A matcher on a textureless sky locks on to whatever faint gradient there is (cloud edges, glare, the structure
  // next to it): patches of a few tens of pixels, each with its own, wrong, smoothly varying disparity.
  constexpr double kBlobScaleFraction = 0.035;  // blob wavelength, as a fraction of the width
  constexpr double kValueScaleFraction = 0.08;  // wavelength of the wrong disparity's variation
  constexpr double kMinWrongPx = 0.5;
  constexpr double kMaxWrongFocalFraction = 0.02;  // up to 2 % of f: 14 px at KITTI's 721 px
  constexpr double kWrongNoisePx = 0.25;
  const int border = !opt.dropouts                    ? 0
                     : opt.invalid_left_border_px < 0 ? defaultBorderPx(frame.width)
                                                      : opt.invalid_left_border_px;
  const std::uint32_t blob_salt = rng.bits(), value_salt = rng.bits();
  const double blob_px = kBlobScaleFraction * frame.width, value_px = kValueScaleFraction * frame.width;
  const auto blobField = [&](int u, int v) {
    return valueNoise2(u / blob_px, v / blob_px, blob_salt) +
           0.5 * valueNoise2(2.3 * u / blob_px, 2.3 * v / blob_px, blob_salt + 1u);
  };
  std::vector<double> field;
  for (int v = 0; v < frame.height; ++v)
    for (int u = border; u < frame.width; ++u)
      if (!std::isfinite(left.depth[static_cast<std::size_t>(v * frame.width + u)]))
        field.push_back(blobField(u, v));
  if (field.empty())
    return;
  // The threshold that leaves the asked share of the sky above it.
  const auto rank = static_cast<std::size_t>(std::min<double>(
      static_cast<double>(field.size()) - 1.0, (1.0 - opt.sky_disparity_fraction) * static_cast<double>(field.size())));
  std::nth_element(field.begin(), field.begin() + static_cast<std::ptrdiff_t>(rank), field.end());
  const double threshold = opt.sky_disparity_fraction >= 1.0 ? -1.0 : field[rank];
  const double max_wrong_px = std::max(kMinWrongPx, kMaxWrongFocalFraction * frame.calibration.focal_px);
  for (int v = 0; v < frame.height; ++v) {
    auto* row = disparity.ptr<float>(v);
    for (int u = border; u < frame.width; ++u) {
      if (std::isfinite(left.depth[static_cast<std::size_t>(v * frame.width + u)]))
        continue;
      const double noise = kWrongNoisePx * rng.normal();  // drawn for every sky pixel: the share never shifts it
      if (!(blobField(u, v) > threshold))
        continue;
      double d =
          kMinWrongPx + (max_wrong_px - kMinWrongPx) * valueNoise2(u / value_px, v / value_px, value_salt) + noise;
      if (opt.quantisation_px > 0.0)
        d = std::round(d / opt.quantisation_px) * opt.quantisation_px;
      row[u] = d > 0.0 ? static_cast<float>(d) : kInvalidDisparity;
    }
  }
}

}  // namespace synthetic
}  // namespace facade
