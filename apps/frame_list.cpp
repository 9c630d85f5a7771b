#include "frame_list.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "facade/dataset.h"
#include "facade/errors.h"

namespace facade::app {

namespace fs = std::filesystem;

bool isFrameName(const std::string& name)
{
  if (name.empty() || name.front() == '.' || name == "summary.json")
    return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

std::optional<ListedFrame> parseFrameLine(const std::string& line, const std::string& origin, const std::string& folder)
{
  std::istringstream words(line);
  std::string name;
  if (!(words >> name) || name.front() == '#')
    return std::nullopt;
  if (!isFrameName(name))
    throw InputError(origin + ": frame name '" + name +
                     "' must be letters, digits, '.', '_' or '-', not start with '.', and not be summary.json");
  ListedFrame frame;
  frame.name = name;
  frame.origin = origin;
  const auto place = [&](const std::string& path) {
    return folder.empty() || fs::path(path).is_absolute() ? path : (fs::path(folder) / path).string();
  };
  std::vector<std::string> keys;
  for (std::string word; words >> word;) {
    const std::size_t equals = word.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == word.size())
      throw InputError(origin + ": '" + word + "' is not key=value (keys: image, disparity, right, probability, up)");
    const std::string key = word.substr(0, equals), value = word.substr(equals + 1);
    if (std::find(keys.begin(), keys.end(), key) != keys.end())
      throw InputError(origin + ": " + key + " given twice for frame " + name);
    keys.push_back(key);
    if (key == "image")
      frame.files.image = place(value);
    else if (key == "disparity")
      frame.files.disparity = place(value);
    else if (key == "right")
      frame.files.right = place(value);
    else if (key == "probability")
      frame.files.probability = place(value);
    else if (key == "up") {
      try {
        frame.files.up = upDirection("up", value);
      } catch (const UsageError& e) {
        throw InputError(origin + ": " + e.what());
      }
    } else
      throw InputError(origin + ": unknown key '" + key + "' (keys: image, disparity, right, probability, up)");
  }
  try {
    if (frame.files.image.empty())
      throw UsageError("no image");
    requireDisparitySource(frame.files);
  } catch (const UsageError&) {
    throw InputError(origin + ": frame " + name + " needs image=PATH with disparity=PATH or right=PATH (and not both)");
  }
  return frame;
}

FrameList::FrameList(const std::string& list)
{
  if (list == "-") {
    streaming_ = true;
    return;
  }
  std::error_code ec;
  if (fs::is_directory(list, ec)) {
    const Dataset dataset = Dataset::load(list);
    if (dataset.appearance_only)
      throw InputError(list +
                       "/dataset.json: an appearance-only dataset (no disparity, no right images): nothing to "
                       "detect facades on");
    encoding_ = dataset.encoding;
    calibration_ = dataset.calibration;
    for (const DatasetFrameFiles& files : dataset.frames) {
      ListedFrame frame;
      frame.name = files.name;
      frame.origin = list + "/dataset.json";
      if (!isFrameName(frame.name))
        throw InputError(frame.origin + ": frame name '" + frame.name + "' cannot name an output folder");
      frame.files.image = files.image;
      // A frame with its disparity file takes it; one with only the pair is matched, as Dataset::readFrame does.
      frame.files.disparity = files.disparity;
      frame.files.right = files.disparity.empty() ? files.right : std::string();
      frames_.push_back(std::move(frame));
    }
    return;
  }
  std::ifstream in(list);
  if (!in)
    throw IoError(list + ": cannot read the frame list");
  const std::string folder = fs::path(list).parent_path().string();
  std::string text;
  for (std::size_t number = 1; std::getline(in, text); ++number) {
    std::optional<ListedFrame> frame = parseFrameLine(text, list + ":" + std::to_string(number), folder);
    if (!frame)
      continue;
    for (const ListedFrame& other : frames_)
      if (other.name == frame->name)
        throw InputError(frame->origin + ": frame name " + frame->name + " already used at " + other.origin);
    frames_.push_back(std::move(*frame));
  }
  if (in.bad())
    throw IoError(list + ": reading the frame list failed");
  if (frames_.empty())
    throw InputError(list +
                     ": no frames (one a line: NAME key=path ..., keys image, disparity, right, probability, "
                     "up)");
}

std::optional<ListedFrame> FrameList::next()
{
  if (!streaming_) {
    if (next_ == frames_.size())
      return std::nullopt;
    return frames_[next_++];
  }
  for (std::string text; std::getline(std::cin, text);) {
    ++line_;
    const std::string origin = "standard input:" + std::to_string(line_);
    try {
      std::optional<ListedFrame> frame = parseFrameLine(text, origin, "");
      if (!frame)
        continue;
      if (std::find(seen_.begin(), seen_.end(), frame->name) != seen_.end())
        throw InputError(origin + ": frame name " + frame->name + " already used");
      seen_.push_back(frame->name);
      return frame;
    } catch (const InputError& e) {
      ListedFrame failed;
      std::istringstream words(text);
      words >> failed.name;
      if (!isFrameName(failed.name) || std::find(seen_.begin(), seen_.end(), failed.name) != seen_.end())
        failed.name.clear();  // no folder of its own: named by its line in the summary
      failed.origin = origin;
      failed.error = e.what();
      return failed;
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> FrameList::size() const
{
  if (streaming_)
    return std::nullopt;
  return frames_.size();
}

}  // namespace facade::app
