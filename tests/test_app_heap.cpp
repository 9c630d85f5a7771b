// The apps' heap policy (app_common.h, useHugePageHeap): after it, a large block comes from the heap, in a mapping
// advised for transparent huge pages; with FACADE_PLAIN_HEAP=1 nothing changes. Each case runs in a child process
// (fork), since the policy cannot be undone in a process.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "app_common.h"

#if defined(__SANITIZE_ADDRESS__)
#define FACADE_TEST_OWN_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FACADE_TEST_OWN_ALLOCATOR 1
#endif
#endif

namespace {

/// The flags of the mapping of /proc/self/smaps that holds \p address ("" when none does), and whether that
/// mapping is the [heap].
struct Mapping
{
  bool found = false;
  bool heap = false;
  std::string flags;
};

Mapping mappingOf(const void* address)
{
  const auto at = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  Mapping result;
  bool inside = false;
  std::string line;
  while (std::getline(smaps, line)) {
    unsigned long long begin = 0, end = 0;
    if (std::sscanf(line.c_str(), "%llx-%llx", &begin, &end) == 2) {  // a mapping's first line
      if (result.found)
        break;
      inside = at >= begin && at < end;
      if (inside) {
        result.found = true;
        result.heap = line.find("[heap]") != std::string::npos;
      }
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      result.flags = line.substr(8);
    }
  }
  return result;
}

bool hasFlag(const std::string& flags, const std::string& flag)
{
  std::istringstream words(flags);
  std::string word;
  while (words >> word)
    if (word == flag)
      return true;
  return false;
}

/// Runs \p body in a child process; its exit code (0: every check held), 100 + n for the n-th failed check.
template <class Body>
int inChild(Body body)
{
  const pid_t pid = fork();
  if (pid == 0)
    _exit(body());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool transparentHugePagesAvailable()
{
  std::ifstream enabled("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string modes;
  std::getline(enabled, modes);
  return !modes.empty() && modes.find("[never]") == std::string::npos;
}

constexpr std::size_t kBlock = std::size_t{16} << 20;  // above glibc's default mmap threshold, below the policy's

TEST(AppHeap, LargeBlocksComeFromAHeapAdvisedForHugePages)
{
#ifdef FACADE_TEST_OWN_ALLOCATOR
  GTEST_SKIP() << "a sanitizer's allocator does not grow the heap: the policy does nothing there";
#else
  if (!transparentHugePagesAvailable())
    GTEST_SKIP() << "this kernel has no transparent huge pages (or they are off)";
  const int code = inChild([] {
    unsetenv("FACADE_PLAIN_HEAP");
    facade::app::useHugePageHeap();
    void* block = std::malloc(kBlock);
    std::memset(block, 1, kBlock);
    // The block may begin below the advised range, which starts at the first 2 MiB boundary of the heap's growth.
    const Mapping m = mappingOf(static_cast<const char*>(block) + kBlock / 2);
    if (!m.found)
      return 101;
    if (!m.heap)
      return 102;
    if (!hasFlag(m.flags, "hg"))
      return 103;
    // A freed block is kept for the next one: the same place again, no new mapping.
    std::free(block);
    void* again = std::malloc(kBlock);
    return again == block ? 0 : 104;
  });
  EXPECT_EQ(code, 0) << "101: block not mapped, 102: not in the heap, 103: heap not advised (hg), 104: not reused";
#endif
}

TEST(AppHeap, PlainHeapLeavesGlibcsDefaults)
{
  const int code = inChild([] {
    setenv("FACADE_PLAIN_HEAP", "1", 1);
    facade::app::useHugePageHeap();
    void* block = std::malloc(kBlock);
    const Mapping m = mappingOf(block);
    if (!m.found)
      return 101;
    return m.heap || hasFlag(m.flags, "hg") ? 102 : 0;
  });
  EXPECT_EQ(code, 0) << "101: block not mapped, 102: the policy was applied although FACADE_PLAIN_HEAP=1";
}

}  // namespace
