#pragma once
/// \file yaml_lint.h
/// \brief Private to libfacade: the plain YAML that cv::FileStorage writes, checked line by line before OpenCV's
/// parser sees it. OpenCV 4.6's YAML parser loops forever or reads out of bounds on some malformed input (found by
/// tests/fuzz); what passes here is what FileStorage itself writes, which it reads back.

#include <string>

namespace facade::detail {

/// \brief Throws facade::InputError naming \p path and the line unless \p text is YAML of the shape FileStorage
/// writes: a "%YAML:1.x" first line, "---" only as the second, then lines that are blank, a comment, `key:` or
/// `key: value`
/// (key: letters, digits, '_', '-', '.' or a quoted string), `- value` or `-` (sequence items), or the
/// continuation of a flow sequence or map ("[ ... ]", "{ ... }") opened on an earlier line; printable ASCII
/// (quoted strings aside), no tabs in indentation.
void requireFileStorageYaml(const std::string& text, const std::string& path);

}  // namespace facade::detail
