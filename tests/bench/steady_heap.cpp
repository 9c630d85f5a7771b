// Linked into every Google Benchmark target (tests/bench/CMakeLists.txt): before main, glibc's heap is fixed so that
// a benchmark's time does not depend on what ran before it in the process. By default glibc returns the top of the
// heap to the kernel on free and serves large blocks by mmap, raising that threshold as such blocks are freed; a
// benchmark that allocates its buffers per call (PCL's IntegralImageNormalEstimation) then faults its pages in anew
// on every iteration in one process history and not in another (PCL's organised pipeline: 59 ms alone, 24 ms after
// other benchmarks, the same build and machine). Here blocks up to 32 MiB come from the heap and freed memory stays
// in the process, the steady state of a long-running process; FACADE_PLAIN_HEAP=1 leaves glibc's defaults.

#include <malloc.h>

#include <cstdlib>
#include <cstring>

namespace {

const bool kSteadyHeap = [] {
  const char* plain = std::getenv("FACADE_PLAIN_HEAP");
  if (plain != nullptr && std::strcmp(plain, "0") != 0)
    return false;
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  return true;
}();

}  // namespace
