#include "cpu_dispatch.h"

#include <atomic>
#include <cstdlib>

namespace facade::detail {

namespace {

bool cpuAndEnvironmentAllowAvx2()
{
#if FACADE_HAVE_AVX2_KERNELS
  return __builtin_cpu_supports("avx2") && std::getenv("FACADE_NO_AVX2") == nullptr;
#else
  return false;
#endif
}

std::atomic<int> forced_off{0};

}  // namespace

bool avx2Enabled()
{
  static const bool allowed = cpuAndEnvironmentAllowAvx2();
  return allowed && forced_off.load(std::memory_order_relaxed) == 0;
}

void setAvx2Enabled(bool enabled)
{
  forced_off.store(enabled ? 0 : 1, std::memory_order_relaxed);
}

}  // namespace facade::detail
