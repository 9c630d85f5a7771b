#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>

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
  constexpr int kMinNumDisparities = 64;
  return std::max(kMinNumDisparities, 16 * ((width + 127) / 128));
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

}  // namespace synthetic
}  // namespace facade
