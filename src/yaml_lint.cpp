#include "yaml_lint.h"

#include <cctype>
#include <sstream>
#include <vector>

#include "facade/errors.h"

namespace facade::detail {

namespace {

bool isKeyChar(char c)
{
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
}

}  // namespace

void requireFileStorageYaml(const std::string& text, const std::string& path)
{
  std::istringstream lines(text);
  std::string line;
  int depth = 0;                       // open flow brackets, [ and {
  std::vector<std::size_t> levels{0};  // the indentations of the open blocks
  bool opens = false;                  // the last line opens a block below it
  for (int number = 1; std::getline(lines, line); ++number) {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    const auto fail = [&](const std::string& why) {
      throw InputError(path + ":" + std::to_string(number) +
                       ": not a valid OpenCV FileStorage file (YAML as cv::FileStorage writes it): " + why);
    };
    if (number == 1) {
      if (line.rfind("%YAML:1.", 0) != 0 || line.size() < 9 ||
          line.find_first_not_of("0123456789", 8) != std::string::npos)
        fail("the first line must be %YAML:1.0");
      continue;
    }
    // "---" starts the one document FileStorage writes, on the second line; a second document after content is
    // what OpenCV's parser loops on.
    if (line == "---") {
      if (number != 2)
        fail("'---' after the second line");
      continue;
    }
    std::size_t at = line.find_first_not_of(' ');
    if (at == std::string::npos || line[at] == '#')
      continue;
    if (line[at] == '\t')
      fail("a tab in the indentation");
    // The line's shape and indentation, unless it continues a flow collection.
    if (depth == 0) {
      const std::size_t indent = at;
      if (indent > levels.back()) {
        if (!opens)
          fail("indented deeper without a 'key:' or '-' opening a block above it");
        levels.push_back(indent);
      } else {
        while (indent < levels.back())
          levels.pop_back();
        if (indent != levels.back())
          fail("an indentation that returns to no open block");
      }
      opens = false;
      bool item = false;
      if (line[at] == '-') {
        if (at + 1 < line.size() && line[at + 1] != ' ')
          fail("'-' not followed by a space");
        item = true;
        at = line.find_first_not_of(' ', at + 1);
        if (at == std::string::npos) {
          opens = true;  // "-" alone: its value is the block below
          continue;
        }
      }
      std::size_t key_end = at;
      if (line[at] == '"') {
        key_end = line.find('"', at + 1);
        if (key_end == std::string::npos)
          fail("an unterminated string");
        ++key_end;
      } else {
        while (key_end < line.size() && isKeyChar(line[key_end]))
          ++key_end;
      }
      const bool is_key = key_end > at && key_end < line.size() && line[key_end] == ':' &&
                          (key_end + 1 == line.size() || line[key_end + 1] == ' ');
      if (is_key) {
        if (item)
          levels.push_back(at);  // "- key: ...": the item's map goes on at the key's column
        const std::size_t value = line.find_first_not_of(' ', key_end + 1);
        // "key:" alone, or "key: !!tag" (an opencv-matrix), opens the block below.
        opens = value == std::string::npos || line.compare(value, 2, "!!") == 0;
        at = key_end + 1;
      } else if (!item && line[at] != '[' && line[at] != '{') {
        fail("a value without a key or a '- '");
      }
    }
    // The rest: values, strings, and the flow brackets they open and close.
    for (std::size_t i = at; i < line.size(); ++i) {
      const char c = line[i];
      if (c == '"' || c == '\'') {
        const std::size_t end = line.find(c, i + 1);
        if (end == std::string::npos)
          fail("an unterminated string");
        i = end;
      } else if (c == '#' && (i == 0 || line[i - 1] == ' ')) {
        break;
      } else if (c == '[' || c == '{') {
        if (++depth > 16)
          fail("flow collections nested deeper than 16");
      } else if (c == ']' || c == '}') {
        if (--depth < 0)
          fail("a closing bracket without its opening one");
      } else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
        fail("a character that is not printable ASCII outside a string");
      }
    }
  }
  if (depth != 0)
    throw InputError(
        path +
        ": not a valid OpenCV FileStorage file (YAML as cv::FileStorage writes it): a flow collection is not closed");
}

}  // namespace facade::detail
