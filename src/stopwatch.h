#pragma once
/// \file stopwatch.h
/// \brief Private to libfacade: the wall-clock stage timings the result structs report.

#include <chrono>

namespace facade::detail {

using Clock = std::chrono::steady_clock;

/// Milliseconds since \p start.
inline double msSince(Clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace facade::detail
