#include "facade/impl/sac_model_normal_weighted_plane.hpp"

#include <pcl/point_types.h>

#include "cpu_dispatch.h"

namespace facade::detail {

namespace {

// The loop is vectorised by the compiler: with -fno-trapping-math (CMakeLists.txt) GCC may evaluate the clamp's
// comparison speculatively. Inlined into both versions below, so each is vectorised for its own target.
inline __attribute__((always_inline)) std::size_t countWithin(const float* x, const float* y, const float* z,
                                                              const float* nx, const float* ny, const float* nz,
                                                              std::size_t n, float a, float b, float c, float offset,
                                                              float px_per_unit, float weight, float cutoff)
{
  unsigned within = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const float residual_px = std::abs(a * x[k] + b * y[k] + c * z[k] + offset) * px_per_unit;
    const float agreement = std::min(std::abs(a * nx[k] + b * ny[k] + c * nz[k]), 1.0f);
    const float e = (1.0f + weight * (1.0f - agreement)) * residual_px;
    within += static_cast<unsigned>(e < cutoff);
  }
  return within;
}

std::size_t countWithinBaseline(const float* x, const float* y, const float* z, const float* nx, const float* ny,
                                const float* nz, std::size_t n, float a, float b, float c, float offset,
                                float px_per_unit, float weight, float cutoff)
{
  return countWithin(x, y, z, nx, ny, nz, n, a, b, c, offset, px_per_unit, weight, cutoff);
}

#if FACADE_HAVE_AVX2_KERNELS
FACADE_TARGET_AVX2 std::size_t countWithinAvx2(const float* x, const float* y, const float* z, const float* nx,
                                               const float* ny, const float* nz, std::size_t n, float a, float b,
                                               float c, float offset, float px_per_unit, float weight, float cutoff)
{
  return countWithin(x, y, z, nx, ny, nz, n, a, b, c, offset, px_per_unit, weight, cutoff);
}
#endif

}  // namespace

std::size_t countWeightedWithin(const float* x, const float* y, const float* z, const float* nx, const float* ny,
                                const float* nz, std::size_t n, float a, float b, float c, float offset,
                                float px_per_unit, float weight, float cutoff)
{
#if FACADE_HAVE_AVX2_KERNELS
  if (avx2Enabled())
    return countWithinAvx2(x, y, z, nx, ny, nz, n, a, b, c, offset, px_per_unit, weight, cutoff);
#endif
  return countWithinBaseline(x, y, z, nx, ny, nz, n, a, b, c, offset, px_per_unit, weight, cutoff);
}

}  // namespace facade::detail

template class facade::SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::Normal>;
template class facade::SampleConsensusModelNormalWeightedPlane<pcl::PointXYZ, pcl::PointNormal>;
