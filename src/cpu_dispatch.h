#pragma once
/// \file cpu_dispatch.h
/// \brief Private to libfacade: which instruction set the hand-vectorised kernels run with.
///
/// The library is built for the x86-64 baseline (SSE2); a few inner loops also have an AVX2 version, compiled with
/// the `target("avx2")` function attribute only (never for the whole build, and never with FMA), and chosen at run
/// time where the CPU has AVX2. Both versions do the same IEEE single-precision operations lane by lane, so they
/// give bit-identical results (tests/test_cpu_dispatch.cpp). Setting FACADE_NO_AVX2 in the environment keeps the
/// SSE2 versions.

#if defined(__x86_64__) && defined(__GNUC__)
#define FACADE_HAVE_AVX2_KERNELS 1
#define FACADE_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define FACADE_HAVE_AVX2_KERNELS 0
#define FACADE_TARGET_AVX2
#endif

namespace facade::detail {

/// Whether the AVX2 kernels run: the CPU has AVX2, FACADE_NO_AVX2 is not set and setAvx2Enabled(false) was not
/// called. Decided once, at the first call.
bool avx2Enabled();

/// For tests: false makes the kernels use SSE2 from now on; true restores the default choice.
void setAvx2Enabled(bool enabled);

}  // namespace facade::detail
