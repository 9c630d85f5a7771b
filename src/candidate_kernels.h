#pragma once
// The SIMD kernels of the support pass (private to libfacade; candidate_support.h): owner assignment for groups of
// columns with SSE2 and AVX2 (the AVX2 one chosen at run time, cpu_dispatch.h). GateEstimate::add's SSE2 kernel is
// in candidate_kernels.cpp too, and sharedEdges' SSE2 kernel (candidate_geometry.h).

#include <cmath>
#include <vector>

#include "cpu_dispatch.h"

namespace facade::detail {

/// The planes of one row of assignOwners(), in priority order: a pixel joins the first plane within \p threshold of
/// its disparity \p d at column \p fx whose gate holds its local mean \p mean, exactly the scalar test
/// |a'u + (b'v + c') - d| < threshold and |mean - plane| < gate in single precision.
struct RowPlanes
{
  std::vector<float> slope_u, row_offset, gate;
  std::vector<int> candidate;  ///< the candidate each plane is

  /// The first accepting plane of one pixel, or -1.
  int firstAccepting(float fx, float d, float mean, float threshold) const
  {
    for (std::size_t j = 0; j < gate.size(); ++j) {
      const float at = slope_u[j] * fx + row_offset[j];
      if (std::abs(at - d) < threshold && std::abs(mean - at) < gate[j])
        return static_cast<int>(j);
    }
    return -1;
  }
};

// The first accepting plane of every pixel of a row, for groups of 4 (SSE2) or 8 (AVX2) columns at once: from
// column x0 while a whole group fits in width, the plane's candidate (-1: none) into owner[x] and its local-mean
// residual (0 where none) into residual[x]; returns the first column not done. The planes are tried in priority
// order for the whole group, until each pixel has one or is invalid: neighbouring pixels mostly go to the same
// plane, so this tests about as many planes as one pixel would. The same single-precision operations as
// RowPlanes::firstAccepting(), lane by lane (no FMA), so the same result.
#if defined(__SSE2__)
int firstAcceptingSse2(const RowPlanes& planes, int x0, int width, const float* d, const float* mean, float threshold,
                       int* owner, float* residual);
#endif
#if FACADE_HAVE_AVX2_KERNELS
FACADE_TARGET_AVX2 int firstAcceptingAvx2(const RowPlanes& planes, int x0, int width, const float* d, const float* mean,
                                          float threshold, int* owner, float* residual);
#endif

}  // namespace facade::detail
