#include "output_set.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include <fcntl.h>
#include <nlohmann/json.hpp>

#include "app_common.h"
#include "facade/errors.h"
#include "facade/io.h"

namespace facade::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestFormat = "facade-outputs/1";

/// The files a previous set's manifest names, or nullopt when \p folder has no readable manifest.
std::optional<std::set<std::string>> manifestFiles(const fs::path& folder)
{
  std::ifstream in(folder / kManifestName);
  if (!in)
    return std::nullopt;
  try {
    const nlohmann::json manifest = nlohmann::json::parse(in);
    if (manifest.value("format", "") != kManifestFormat || !manifest.contains("files") || !manifest["files"].is_array())
      return std::nullopt;
    std::set<std::string> files;
    for (const auto& name : manifest["files"]) {
      if (!name.is_string())
        return std::nullopt;
      files.insert(name.get<std::string>());
    }
    return files;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

/// Removes a previous set from \p folder: the files its manifest names, the manifest, then the folder if that
/// leaves it empty (anything else stays).
void removeSet(const fs::path& folder)
{
  std::error_code ec;
  if (const auto files = manifestFiles(folder))
    for (const std::string& name : *files)
      fs::remove(folder / name, ec);
  fs::remove(folder / kManifestName, ec);
  fs::remove(folder, ec);  // only when empty
}

}  // namespace

OutputSet::OutputSet(const std::string& folder) : folder_(folder)
{
  std::error_code ec;
  const fs::path path(folder);
  if (fs::exists(path, ec)) {
    if (!fs::is_directory(path, ec))
      throw UsageError("--out " + folder + ": exists and is not a folder");
    const std::optional<std::set<std::string>> files = manifestFiles(path);
    for (const auto& entry : fs::directory_iterator(path, ec)) {
      const std::string name = entry.path().filename().string();
      if (name == kManifestName && files)
        continue;
      if (!files || !files->count(name) || !entry.is_regular_file())
        throw UsageError("--out " + folder + ": holds " + name + ", which no facade run wrote there" +
                         (files ? "" : " (no " + std::string(kManifestName) + ")") +
                         ": give a new or empty folder, or one a previous run wrote");
    }
  }
  const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  fs::create_directories(parent, ec);
  std::string temp = (parent / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  if (::mkdtemp(temp.data()) == nullptr)
    throw IoError(folder + ": cannot create a temporary folder beside it: " + std::strerror(errno));
  temp_ = temp;
}

OutputSet::~OutputSet()
{
  if (committed_ || temp_.empty())
    return;
  std::error_code ec;
  fs::remove_all(temp_, ec);  // this run's own folder, named by mkdtemp
}

std::string OutputSet::path(const std::string& name) const
{
  return temp_ + "/" + name;
}

void OutputSet::commit()
{
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(temp_, ec))
    if (entry.is_regular_file())
      files.push_back(entry.path().filename().string());
  std::sort(files.begin(), files.end());
  const nlohmann::ordered_json manifest = {{"format", kManifestFormat}, {"files", files}};
  writeTextFile(path(kManifestName), manifest.dump(2) + "\n");

  const fs::path folder(folder_);
  if (!fs::exists(folder, ec)) {
    if (std::rename(temp_.c_str(), folder_.c_str()) != 0)
      throw IoError(folder_ + ": cannot put the outputs in place: " + std::strerror(errno));
  } else if (::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, folder_.c_str(), RENAME_EXCHANGE) == 0) {
    removeSet(temp_);  // the previous set, now at the temporary name
  } else {
    // No exchange on this file system: the previous set goes aside first, then the new one takes its name.
    std::string aside = temp_ + "-old";
    if (std::rename(folder_.c_str(), aside.c_str()) != 0)
      throw IoError(folder_ + ": cannot move the previous outputs aside: " + std::strerror(errno));
    if (std::rename(temp_.c_str(), folder_.c_str()) != 0) {
      const int error = errno;
      std::rename(aside.c_str(), folder_.c_str());
      throw IoError(folder_ + ": cannot put the outputs in place: " + std::strerror(error));
    }
    removeSet(aside);
  }
  committed_ = true;
}

}  // namespace facade::app
