// Every committed fuzz seed (tests/fuzz/corpus/) and every input a fuzzer once crashed on (tests/fuzz/regressions/)
// through the fuzz targets' bodies: each reader either reads the input or refuses it with facade::InputError /
// IoError. Runs in the ordinary suite (and under ASan + UBSan in CI); the fuzzers themselves need Clang.

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "fuzz/fuzz_targets.h"

namespace {

namespace fs = std::filesystem;

using Body = std::function<void(const std::uint8_t*, std::size_t)>;

// The files of tests/fuzz/<kind>/<target>/, sorted.
std::vector<fs::path> inputsOf(const std::string& kind, const std::string& target)
{
  std::vector<fs::path> files;
  const fs::path folder = fs::path(FACADE_SOURCE_DIR) / "tests" / "fuzz" / kind / target;
  if (fs::is_directory(folder))
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.is_regular_file())
        files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

void runEvery(const std::string& target, const Body& body, std::size_t min_seeds)
{
  const std::vector<fs::path> seeds = inputsOf("corpus", target);
  EXPECT_GE(seeds.size(), min_seeds) << target << ": its seed corpus is missing";
  std::vector<fs::path> inputs = seeds;
  for (const fs::path& regression : inputsOf("regressions", target))
    inputs.push_back(regression);
  for (const fs::path& input : inputs) {
    std::ifstream in(input, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    try {
      body(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const facade::fuzz::Finding& finding) {
      ADD_FAILURE() << input << ": " << finding.what();
    }
  }
}

TEST(FuzzInputs, ImageReaders)
{
  runEvery("fuzz_image", facade::fuzz::readImageInput, 8);
}
TEST(FuzzInputs, PcdLifting)
{
  runEvery("fuzz_pcd", facade::fuzz::readPcdInput, 3);
}
TEST(FuzzInputs, ModelFile)
{
  runEvery("fuzz_model", facade::fuzz::readModelInput, 1);
}
TEST(FuzzInputs, Documents)
{
  runEvery("fuzz_documents", facade::fuzz::readDocumentInput, 4);
}

}  // namespace
