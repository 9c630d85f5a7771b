#pragma once
// A --frames run: each frame into OUT/NAME/ (its own output set), a progress line per frame on stderr, a frame that
// fails reported and the others still run, OUT/summary.json written last with this run's frames.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "frame_list.h"
#include "output_set.h"

namespace facade::app {

/// What one frame's work reports back for the summary and its progress line.
struct FrameRecord
{
  std::vector<std::pair<std::string, double>> timing;  ///< the frame's timing.json stages
  std::string message;                                 ///< e.g. "3 facade(s)"
  std::vector<int> facade_ids;  ///< facade k of the frame is the facade with id facade_ids[k - 1] of the sequence
};

class Sequence
{
public:
  /// \p out is created when missing; an OUT/summary.json that is not a facade summary is a UsageError (it is
  /// replaced at the end). \p app names the lines on stderr; \p count is the number of frames when known.
  Sequence(const std::string& out, std::string app, std::optional<std::size_t> count);

  /// Runs one frame: OUT/NAME begun as an output set, \p work writes into it, then it is committed. An exception
  /// fails the frame alone: reported on stderr and in the summary with its name, origin and reason, its folder
  /// left as it was.
  void run(const ListedFrame& frame, const std::function<FrameRecord(OutputSet&)>& work);

  /// Writes OUT/summary.json and a last line; returns 0 when every frame went through, else the highest exit code
  /// of the failures (1 usage, 2 input, 3 processing).
  int finish();

private:
  struct Entry
  {
    std::string name;
    std::string origin;
    int exit_code = 0;
    std::string error;
    FrameRecord record;
    double wall_ms = 0.0;  ///< begun to committed, this process
  };
  std::string out_;
  std::string app_;
  std::optional<std::size_t> count_;
  std::vector<Entry> entries_;
};

/// The summary's name in a --frames output folder.
constexpr const char* kSummaryName = "summary.json";

}  // namespace facade::app
