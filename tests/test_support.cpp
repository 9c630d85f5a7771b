#include "test_support.h"

#include <array>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <sys/wait.h>
#include <unistd.h>

namespace facade::test {

TempDir::TempDir()
{
  static std::atomic<int> counter{0};
  const auto base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("facade-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    if (std::filesystem::create_directory(path_))
      break;
  }
}

TempDir::~TempDir()
{
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::filesystem::path sharedDataDir()
{
  std::filesystem::path dir = FACADE_SHARED_DATA_DIR;
  if (const char* env = std::getenv("FACADE_SHARED_DATA"))
    dir = env;
  if (!std::filesystem::is_directory(dir))
    return {};
  return dir;
}

std::string appPath(const std::string& name)
{
  return (std::filesystem::path(FACADE_BINARY_DIR) / name).string();
}

int runCommand(const std::string& command, std::string* output)
{
  const std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe)
    return -1;
  std::array<char, 4096> buffer{};
  std::string text;
  size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    text.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  if (output)
    *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace facade::test
