#pragma once
/// \file errors.h
/// \brief The two exception types every facade entry point throws.

#include <stdexcept>
#include <string>

namespace facade {

/// \brief Input that cannot be processed: wrong size, depth, channel count, malformed content, bad parameter.
/// The message names the input (a file path or the argument) and what is wrong with it.
class InputError : public std::invalid_argument
{
public:
  explicit InputError(const std::string& what) : std::invalid_argument(what) {}
};

/// \brief A file that cannot be opened, read, written or renamed.
class IoError : public std::runtime_error
{
public:
  explicit IoError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace facade
