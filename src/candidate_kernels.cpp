#include "candidate_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "candidate_geometry.h"
#include "candidate_support.h"

namespace facade::detail {

void GateEstimate::add(const float* residuals, int count)
{
  // Residuals beyond the range all go to the last bin, which gate() never needs to read into: half of them lie
  // below the median. Without a branch, as the bin varies from pixel to pixel.
  const double per_bin = kBins / range_;
  int i = 0;
#if defined(__SSE2__)
  // The bins of two residuals at a time, with the same double arithmetic; min() sends those beyond the range
  // (and a NaN, which never occurs here) to the last bin as the scalar test does.
  const __m128d scale = _mm_set1_pd(per_bin), last = _mm_set1_pd(static_cast<double>(kBins));
  const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  for (; i + 2 <= count; i += 2) {
    const __m128d two =
        _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(residuals + i))));
    const __m128i bin = _mm_cvttpd_epi32(_mm_min_pd(_mm_mul_pd(_mm_and_pd(two, magnitude), scale), last));
    ++bins_[static_cast<std::size_t>(_mm_cvtsi128_si32(bin))];
    ++bins_[static_cast<std::size_t>(_mm_cvtsi128_si32(_mm_shuffle_epi32(bin, 1)))];
  }
#endif
  for (; i < count; ++i) {
    const double bin = std::abs(residuals[i]) * per_bin;
    ++bins_[bin < kBins ? static_cast<std::size_t>(bin) : kBins];
  }
  total_ += static_cast<std::size_t>(count);
}

#if defined(__SSE2__)
int firstAcceptingSse2(const RowPlanes& planes, int x0, int width, const float* d, const float* mean, float threshold,
                       int* owner, float* residual)
{
  const __m128 limit = _mm_set1_ps(threshold);
  const __m128 magnitude = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const std::size_t n = planes.gate.size();
  int x = x0;
  for (; x + 4 <= width; x += 4) {
    const __m128 disparity = _mm_loadu_ps(d + x), local = _mm_loadu_ps(mean + x);
    const __m128 u = _mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(x), _mm_set_epi32(3, 2, 1, 0)));
    // An invalid pixel (NaN) never passes the comparisons; counting it as resolved only ends the loop sooner.
    __m128 resolved = _mm_or_ps(_mm_cmpunord_ps(disparity, disparity), _mm_cmpunord_ps(local, local));
    __m128i taker = _mm_set1_epi32(-1);
    __m128 taken_residual = _mm_setzero_ps();
    for (std::size_t j = 0; j < n && _mm_movemask_ps(resolved) != 0xF; ++j) {
      const __m128 at = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(planes.slope_u[j]), u), _mm_set1_ps(planes.row_offset[j]));
      const __m128 off_mean = _mm_sub_ps(local, at);
      const __m128 accepted = _mm_andnot_ps(
          resolved, _mm_and_ps(_mm_cmplt_ps(_mm_and_ps(_mm_sub_ps(at, disparity), magnitude), limit),
                               _mm_cmplt_ps(_mm_and_ps(off_mean, magnitude), _mm_set1_ps(planes.gate[j]))));
      const __m128i mask = _mm_castps_si128(accepted);
      taker = _mm_or_si128(_mm_andnot_si128(mask, taker), _mm_and_si128(mask, _mm_set1_epi32(planes.candidate[j])));
      taken_residual = _mm_or_ps(_mm_andnot_ps(accepted, taken_residual), _mm_and_ps(accepted, off_mean));
      resolved = _mm_or_ps(resolved, accepted);
    }
    _mm_storeu_si128(reinterpret_cast<__m128i*>(owner + x), taker);
    _mm_storeu_ps(residual + x, taken_residual);
  }
  return x;
}
#endif

#if FACADE_HAVE_AVX2_KERNELS
FACADE_TARGET_AVX2 int firstAcceptingAvx2(const RowPlanes& planes, int x0, int width, const float* d, const float* mean,
                                          float threshold, int* owner, float* residual)
{
  const __m256 limit = _mm256_set1_ps(threshold);
  const __m256 magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const std::size_t n = planes.gate.size();
  int x = x0;
  for (; x + 8 <= width; x += 8) {
    const __m256 disparity = _mm256_loadu_ps(d + x), local = _mm256_loadu_ps(mean + x);
    const __m256 u =
        _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(x), _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0)));
    __m256 resolved =
        _mm256_or_ps(_mm256_cmp_ps(disparity, disparity, _CMP_UNORD_Q), _mm256_cmp_ps(local, local, _CMP_UNORD_Q));
    __m256 taker = _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    __m256 taken_residual = _mm256_setzero_ps();
    for (std::size_t j = 0; j < n && _mm256_movemask_ps(resolved) != 0xFF; ++j) {
      const __m256 at =
          _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(planes.slope_u[j]), u), _mm256_set1_ps(planes.row_offset[j]));
      const __m256 off_mean = _mm256_sub_ps(local, at);
      const __m256 within_threshold =
          _mm256_cmp_ps(_mm256_and_ps(_mm256_sub_ps(at, disparity), magnitude), limit, _CMP_LT_OQ);
      const __m256 within_gate =
          _mm256_cmp_ps(_mm256_and_ps(off_mean, magnitude), _mm256_set1_ps(planes.gate[j]), _CMP_LT_OQ);
      const __m256 accepted = _mm256_andnot_ps(resolved, _mm256_and_ps(within_threshold, within_gate));
      taker = _mm256_blendv_ps(taker, _mm256_castsi256_ps(_mm256_set1_epi32(planes.candidate[j])), accepted);
      taken_residual = _mm256_blendv_ps(taken_residual, off_mean, accepted);
      resolved = _mm256_or_ps(resolved, accepted);
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(owner + x), _mm256_castps_si256(taker));
    _mm256_storeu_ps(residual + x, taken_residual);
  }
  return x;
}
#endif

std::vector<int> sharedEdges(const std::vector<int>& owner, int width, int height, std::size_t n)
{
#if defined(__SSE2__)
  std::vector<int> shared(n * n, 0);
  for (int y = 0; y < height; ++y) {
    const int* row = owner.data() + static_cast<std::size_t>(y) * width;
    const int* next = y + 1 < height ? row + width : nullptr;
    int x = 0;
    // Four points at a time, skipped when each has the owner of its right and lower neighbours (a support's
    // inside, or points of no candidate): only boundaries count.
    for (; next && x + 5 <= width; x += 4) {
      const __m128i here = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x));
      const __m128i same =
          _mm_and_si128(_mm_cmpeq_epi32(here, _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x + 1))),
                        _mm_cmpeq_epi32(here, _mm_loadu_si128(reinterpret_cast<const __m128i*>(next + x))));
      if (_mm_movemask_ps(_mm_castsi128_ps(same)) == 0xF)
        continue;
      for (int i = x; i < x + 4; ++i)
        countEdge(shared, n, row[i], row[i + 1]), countEdge(shared, n, row[i], next[i]);
    }
    countRowEdges(row, next, x, width, shared, n);
  }
  return shared;
#else
  return sharedEdgesScalar(owner, width, height, n);
#endif
}

}  // namespace facade::detail
