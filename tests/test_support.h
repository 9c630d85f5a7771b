#pragma once
// Shared helpers for the gtest suite: temporary folders, paths to the shared real data, app paths.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace facade::test {

/// A fresh, empty folder under the system temp dir, removed when the object goes out of scope.
class TempDir
{
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
  std::filesystem::path path_;
};

/// ../shared/data (or $FACADE_SHARED_DATA); empty when the folder does not exist.
std::filesystem::path sharedDataDir();

/// Path of an app built at the top of the build tree (e.g. "facade_planes").
std::string appPath(const std::string& name);

/// Runs a shell command, returns its exit status (0..255), stdout+stderr into \p output.
int runCommand(const std::string& command, std::string* output = nullptr);

}  // namespace facade::test

/// Skips the test with a clear message when ../shared/data/<sub> is not there.
#define FACADE_REQUIRE_SHARED_DATA(sub, dir_var)                                                        \
  std::filesystem::path dir_var = ::facade::test::sharedDataDir();                                      \
  if (dir_var.empty() || !std::filesystem::exists(dir_var / (sub)))                                     \
    GTEST_SKIP() << "shared data folder '" << (sub) << "' not found (set FACADE_SHARED_DATA): skipped"; \
  dir_var /= (sub)
