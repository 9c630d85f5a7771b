#pragma once
// The frames of a --frames run: a dataset folder, a list file (one frame a line, `NAME key=path ...`) or standard
// input read line by line as the lines come (a live feed).

#include <cstddef>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "app_common.h"
#include "facade/calibration.h"
#include "facade/io.h"

namespace facade::app {

/// One frame of the list: its name (the output folder's), its files, and where it was given.
struct ListedFrame
{
  std::string name;
  FrameFiles files;
  std::string origin;  ///< "LIST:LINE" or "DIR/dataset.json", for messages
  std::string error;   ///< a line of standard input that could not be read: why (the frame then fails alone)
};

/// Whether \p name can name a frame: [A-Za-z0-9._-]+, not starting with '.' (no ".", "..", hidden or temporary
/// folder) and not "summary.json".
bool isFrameName(const std::string& name);

class FrameList
{
public:
  /// \p list is a dataset folder (docs/dataset.md), a list file, or "-" for standard input. A folder or a file is
  /// read and checked whole here: InputError naming the file and line for a malformed line, an unknown key, a key
  /// given twice, a name that is not isFrameName() or is used twice, a frame without image= or without exactly one of
  /// disparity= and right=;
  /// IoError when it cannot be read. Paths in a list file are relative to its folder.
  explicit FrameList(const std::string& list);

  /// The next frame, or nothing at the end. From standard input, a line that cannot be read comes back with its
  /// error set (named by its line when it has no readable name) and the others still come.
  std::optional<ListedFrame> next();

  /// The number of frames, when known before they come (not for standard input).
  std::optional<std::size_t> size() const;

  /// A dataset folder's encoding and calibration (dataset.json), for the flags not given.
  std::optional<DisparityEncoding> encoding() const { return encoding_; }
  std::optional<StereoCalibration> calibration() const { return calibration_; }

private:
  std::vector<ListedFrame> frames_;
  std::size_t next_ = 0;
  bool streaming_ = false;
  std::size_t line_ = 0;
  std::vector<std::string> seen_;  // names given so far on standard input
  std::optional<DisparityEncoding> encoding_;
  std::optional<StereoCalibration> calibration_;
};

/// Reads one list line (\p line, without its newline) given at \p origin, paths relative to \p folder (empty: as
/// given). Returns nothing for a blank or comment line; InputError naming \p origin for a malformed one.
std::optional<ListedFrame> parseFrameLine(const std::string& line, const std::string& origin,
                                          const std::string& folder);

}  // namespace facade::app
