#include "sequence.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app_common.h"
#include "facade/errors.h"
#include "facade/io.h"

namespace facade::app {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSummaryFormat = "facade-summary/1";

/// The median of \p values (empty: nothing).
std::optional<double> median(std::vector<double> values)
{
  if (values.empty())
    return std::nullopt;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double stage(const FrameRecord& record, const std::string& name)
{
  for (const auto& [key, ms] : record.timing)
    if (key == name)
      return ms;
  return 0.0;
}

}  // namespace

Sequence::Sequence(const std::string& out, std::string app, std::optional<std::size_t> count)
    : out_(out), app_(std::move(app)), count_(count)
{
  const fs::path summary = fs::path(out) / kSummaryName;
  std::error_code ec;
  if (fs::exists(summary, ec)) {
    bool ours = false;
    if (std::ifstream in(summary); in && fs::is_regular_file(summary, ec)) {
      try {
        ours = nlohmann::json::parse(in).value("format", "") == kSummaryFormat;
      } catch (const nlohmann::json::exception&) {
      }
    }
    if (!ours)
      throw UsageError("--out " + out + ": holds " + kSummaryName +
                       ", which no facade run wrote there: give a new folder, or one a previous --frames run wrote");
  }
  fs::create_directories(out, ec);
  if (!fs::is_directory(out, ec))
    throw IoError(out + ": cannot create the output folder" + (ec ? ": " + ec.message() : std::string()));
}

void Sequence::run(const ListedFrame& frame, const std::function<FrameRecord(OutputSet&)>& work)
{
  Entry entry;
  entry.name = frame.name;
  entry.origin = frame.origin;
  const auto start = std::chrono::steady_clock::now();
  try {
    if (!frame.error.empty())
      throw InputError(frame.error);
    OutputSet outputs((fs::path(out_) / frame.name).string());
    entry.record = work(outputs);
    outputs.commit();
  } catch (const std::exception& e) {
    const ErrorReport report = describeError(e);
    entry.exit_code = report.code;
    entry.error = report.kind + ": " + report.message;
  }
  entry.wall_ms = msSince(start);
  entries_.push_back(std::move(entry));
  const Entry& done = entries_.back();
  std::ostringstream line;
  line << app_ << ": frame " << entries_.size();
  if (count_)
    line << "/" << *count_;
  line << " " << (done.name.empty() ? done.origin : done.name) << ": ";
  if (done.exit_code == 0)
    line << done.record.message << ", " << std::fixed << std::setprecision(1) << stage(done.record, "total")
         << " ms processing, " << done.wall_ms << " ms in all";
  else
    line << "failed (" << done.origin << "): " << done.error;
  std::cerr << line.str() << "\n";
}

int Sequence::finish()
{
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  std::vector<double> processing, wall;  // of the frames that went through, after the first frame of the run
  int exit_code = kOk;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& entry = entries_[i];
    nlohmann::ordered_json item;
    item["name"] = entry.name.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(entry.name);
    item["origin"] = entry.origin;
    if (entry.exit_code == 0) {
      item["status"] = "ok";
      nlohmann::ordered_json stages = nlohmann::ordered_json::object();
      for (const auto& [name, ms] : entry.record.timing)
        stages[name] = ms;
      item["facade_ids"] = entry.record.facade_ids;
      item["stages_ms"] = std::move(stages);
      item["wall_ms"] = entry.wall_ms;
      if (i > 0) {
        processing.push_back(stage(entry.record, "total"));
        wall.push_back(entry.wall_ms);
      }
    } else {
      item["status"] = "failed";
      item["exit_code"] = entry.exit_code;
      item["error"] = entry.error;
      exit_code = std::max(exit_code, entry.exit_code);
      ++failed;
    }
    frames.push_back(std::move(item));
  }
  const auto number = [](std::optional<double> x) { return x ? nlohmann::ordered_json(*x) : nlohmann::ordered_json(); };
  nlohmann::ordered_json summary;
  summary["format"] = kSummaryFormat;
  summary["frames_ok"] = entries_.size() - failed;
  summary["frames_failed"] = failed;
  summary["median_ms_after_first"] = {{"total", number(median(processing))}, {"wall", number(median(wall))}};
  summary["frames"] = std::move(frames);
  writeTextFile((fs::path(out_) / kSummaryName).string(), summary.dump(2) + "\n");
  std::cerr << app_ << ": " << entries_.size() - failed << " of " << entries_.size() << " frame(s) written to " << out_
            << (failed ? ", " + std::to_string(failed) + " failed" : std::string()) << "\n";
  return exit_code;
}

}  // namespace facade::app
