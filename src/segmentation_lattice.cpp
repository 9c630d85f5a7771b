#include "segmentation_lattice.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "facade/plane_fit.h"
#include "facade/uvd_cloud.h"

namespace facade::detail {

cv::Mat Lattice::coarseProbability(const cv::Mat& probability) const
{
  cv::Mat out(coarseHeight(), coarseWidth(), CV_32FC1, cv::Scalar(0));
  cv::Mat count(out.size(), CV_32SC1, cv::Scalar(0));
  for (int v = 0; v < height; ++v) {
    const float* p = probability.ptr<float>(v);
    float* o = out.ptr<float>(v / step);
    int* c = count.ptr<int>(v / step);
    for (int u = 0; u < width; ++u) {
      o[u / step] += p[u];
      ++c[u / step];
    }
  }
  for (int bv = 0; bv < out.rows; ++bv) {
    float* o = out.ptr<float>(bv);
    const int* c = count.ptr<int>(bv);
    for (int bu = 0; bu < out.cols; ++bu)
      o[bu] = std::min(1.0f, std::max(0.0f, o[bu] / static_cast<float>(c[bu])));
  }
  return out;
}

cv::Mat Lattice::coarseDisparity(const cv::Mat& disparity_px) const
{
  const int cw = coarseWidth(), ch = coarseHeight();
  std::vector<double> sum(static_cast<std::size_t>(cw) * ch, 0.0);
  std::vector<int> valid(sum.size(), 0), pixels(sum.size(), 0);
  for (int v = 0; v < height; ++v) {
    const float* d = disparity_px.ptr<float>(v);
    const std::size_t row = static_cast<std::size_t>(v / step) * cw;
    for (int u = 0; u < width; ++u) {
      const std::size_t b = row + static_cast<std::size_t>(u / step);
      ++pixels[b];
      if (isValidDisparity(d[u])) {
        sum[b] += d[u];
        ++valid[b];
      }
    }
  }
  cv::Mat out(ch, cw, CV_32FC1);
  float* o = out.ptr<float>();
  for (std::size_t b = 0; b < sum.size(); ++b)
    o[b] = 2 * valid[b] >= pixels[b] && valid[b] > 0 ? static_cast<float>(sum[b] / valid[b])
                                                     : std::numeric_limits<float>::quiet_NaN();
  return out;
}

// Block bu covers the pixels step·bu .. step·bu + step - 1: its centre is u = step·bu + (step - 1) / 2.
Plane Lattice::toCoarse(const Plane& plane) const
{
  const double half = 0.5 * (step - 1);
  return Plane(plane.a() * step, plane.b() * step, plane.c() + (plane.a() + plane.b()) * half);
}

Plane Lattice::toFine(const Plane& plane) const
{
  const double a = plane.a() / step, b = plane.b() / step;
  const double half = 0.5 * (step - 1);
  return Plane(a, b, plane.c() - (a + b) * half);
}

std::vector<Plane> Lattice::toCoarse(const std::vector<Plane>& planes) const
{
  std::vector<Plane> out;
  out.reserve(planes.size());
  for (const Plane& plane : planes)
    out.push_back(toCoarse(plane));
  return out;
}

namespace {

/// Whether the blocks around block (bu, bv) (3 × 3, clipped to the lattice) all hold its value.
template <class T>
bool uniformAround(const cv::Mat& coarse, int bu, int bv)
{
  const T own = coarse.at<T>(bv, bu);
  for (int y = std::max(0, bv - 1); y <= std::min(coarse.rows - 1, bv + 1); ++y)
    for (int x = std::max(0, bu - 1); x <= std::min(coarse.cols - 1, bu + 1); ++x)
      if (coarse.at<T>(y, x) != own)
        return false;
  return true;
}

/// CV_8UC1 per block of \p coarse: 1 where uniformAround, else 0.
template <class T>
cv::Mat uniformBlocks(const cv::Mat& coarse)
{
  cv::Mat uniform(coarse.size(), CV_8UC1);
  for (int bv = 0; bv < coarse.rows; ++bv)
    for (int bu = 0; bu < coarse.cols; ++bu)
      uniform.at<std::uint8_t>(bv, bu) = uniformAround<T>(coarse, bu, bv) ? 1 : 0;
  return uniform;
}

}  // namespace

cv::Mat Lattice::fine(const cv::Mat& coarse) const
{
  cv::Mat out(height, width, CV_8UC1);
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* c = coarse.ptr<std::uint8_t>(v / step);
    std::uint8_t* o = out.ptr<std::uint8_t>(v);
    for (int u = 0; u < width; ++u)
      o[u] = c[u / step];
  }
  return out;
}

cv::Mat Lattice::boundary(const cv::Mat& coarse) const
{
  const cv::Mat uniform = uniformBlocks<std::uint8_t>(coarse);
  return fine(uniform == 0);
}

FacadeLabels Lattice::fineLabels(const FacadeLabels& coarse, const cv::Mat& disparity_px, const cv::Mat& building_mask,
                                 double boundary_band_px, double refit_band_px, bool enclosed_holes_only) const
{
  FacadeLabels fine;
  fine.energy = coarse.energy;
  fine.summary = coarse.summary;
  fine.labellings = coarse.labellings;
  fine.ms = coarse.ms;
  fine.planes.reserve(coarse.planes.size());
  for (const Plane& plane : coarse.planes)
    fine.planes.push_back(toFine(plane));

  const cv::Mat& labels = coarse.labels;
  const cv::Mat uniform = uniformBlocks<std::uint16_t>(labels);
  fine.labels.create(height, width, CV_16UC1);
  for (int v = 0; v < height; ++v) {
    const int bv = v / step;
    const std::uint8_t* same = uniform.ptr<std::uint8_t>(bv);
    const float* d = disparity_px.ptr<float>(v);
    const std::uint8_t* inside = building_mask.ptr<std::uint8_t>(v);
    std::uint16_t* out = fine.labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < width; ++u) {
      const int bu = u / step;
      const std::uint16_t own = labels.at<std::uint16_t>(bv, bu);
      if (!inside[u]) {
        out[u] = 0;
        continue;
      }
      if (same[bu]) {
        out[u] = own;
        continue;
      }
      if (!isValidDisparity(d[u])) {  // at a boundary: no hole of one facade's
        out[u] = enclosed_holes_only ? std::uint16_t{0} : own;
        continue;
      }
      // A boundary: the block's plane while the pixel lies in its refit band, else the plane of the blocks around
      // that explains the pixel best, if one does.
      if (own != 0 && fine.planes[own - 1U].residualPx(u, v, d[u]) < refit_band_px) {
        out[u] = own;
        continue;
      }
      std::uint16_t best = 0;
      double best_residual = boundary_band_px;
      bool unlabelled_near = false;
      for (int y = std::max(0, bv - 1); y <= std::min(labels.rows - 1, bv + 1); ++y)
        for (int x = std::max(0, bu - 1); x <= std::min(labels.cols - 1, bu + 1); ++x) {
          const std::uint16_t k = labels.at<std::uint16_t>(y, x);
          if (k == 0) {
            unlabelled_near = true;
            continue;
          }
          const double r = fine.planes[k - 1U].residualPx(u, v, d[u]);
          if (r < best_residual || (r == best_residual && best != 0 && k < best)) {
            best = k;
            best_residual = r;
          }
        }
      out[u] = best != 0 ? best : (unlabelled_near ? std::uint16_t{0} : own);
    }
  }

  // A label the boundary rules left with fewer pixels than one block holds is a remnant of the coarse labelling
  // (which has nothing smaller than a block): none.
  const std::size_t n = fine.planes.size();
  std::vector<int> count(n, 0);
  for (int v = 0; v < height; ++v) {
    const std::uint16_t* l = fine.labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < width; ++u)
      if (l[u] != 0)
        ++count[l[u] - 1U];
  }
  if (std::any_of(count.begin(), count.end(), [&](int c) { return c > 0 && c < step * step; }))
    for (int v = 0; v < height; ++v) {
      std::uint16_t* l = fine.labels.ptr<std::uint16_t>(v);
      for (int u = 0; u < width; ++u)
        if (l[u] != 0 && count[l[u] - 1U] < step * step)
          l[u] = 0;
    }
  // The labels' pixel counts and the fits of their pixels within the band, for the caller. The planes stay the
  // coarse labelling's (fitted there to block means): the segmenter refits each facade's plane to its pixels after
  // the merge and the split (refitting here, before them, measured worse: docs/facade_labeling.md).
  std::vector<PlaneFit> fits(n);
  fine.pixels.assign(n, 0);
  for (int v = 0; v < height; ++v) {
    const std::uint16_t* l = fine.labels.ptr<std::uint16_t>(v);
    const float* d = disparity_px.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      if (l[u] == 0)
        continue;
      ++fine.pixels[l[u] - 1U];
      if (isValidDisparity(d[u]) && fine.planes[l[u] - 1U].residualPx(u, v, d[u]) < refit_band_px)
        fits[l[u] - 1U].add(u, v, d[u]);
    }
  }
  fine.fits = std::move(fits);
  return fine;
}

}  // namespace facade::detail
