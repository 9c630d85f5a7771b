// A libFuzzer executable for one body of fuzz_targets.h, chosen at compile time (FACADE_FUZZ_TARGET): a Finding
// aborts, and libFuzzer keeps the input.

#include <cstdio>
#include <cstdlib>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  try {
    facade::fuzz::FACADE_FUZZ_TARGET(data, size);
  } catch (const facade::fuzz::Finding& finding) {
    std::fprintf(stderr, "%s\n", finding.what());
    std::abort();
  }
  return 0;
}
