#include "image_header.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdint>
#include <cstring>

namespace facade::detail {

namespace {

std::uint64_t bigEndian(const std::string& bytes, std::size_t at, int count)
{
  std::uint64_t value = 0;
  for (int i = 0; i < count; ++i)
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return value;
}

std::int64_t littleEndian32(const std::string& bytes, std::size_t at)
{
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i)
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  return static_cast<std::int32_t>(value);
}

cv::Size clamped(std::uint64_t width, std::uint64_t height)
{
  const auto side = [](std::uint64_t v) { return static_cast<int>(std::min<std::uint64_t>(v, INT_MAX)); };
  return cv::Size(side(width), side(height));
}

std::optional<cv::Size> png(const std::string& bytes)
{
  // Signature, then the IHDR chunk: length, "IHDR", width, height (big-endian).
  if (bytes.size() < 24 || bytes.compare(12, 4, "IHDR") != 0)
    return std::nullopt;
  return clamped(bigEndian(bytes, 16, 4), bigEndian(bytes, 20, 4));
}

std::optional<cv::Size> pnm(const std::string& bytes)
{
  // "P1".."P6", then width and height.
  std::size_t at = 2;
  std::uint64_t width = 0, height = 0;
  if (!readPnmNumber(bytes, at, width) || !readPnmNumber(bytes, at, height))
    return std::nullopt;
  return clamped(width, height);
}

std::optional<cv::Size> jpeg(const std::string& bytes)
{
  // Markers after SOI: FF xx, most with a big-endian length; a start-of-frame (C0-CF but C4, C8, CC) holds
  // precision, height, width.
  std::size_t at = 2;
  while (at + 4 <= bytes.size()) {
    if (static_cast<unsigned char>(bytes[at]) != 0xFF)
      return std::nullopt;
    const auto marker = static_cast<unsigned char>(bytes[at + 1]);
    if (marker == 0xFF) {  // fill byte
      ++at;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      at += 2;
      continue;
    }
    const std::uint64_t length = bigEndian(bytes, at + 2, 2);
    const bool frame = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (at + 9 > bytes.size())
        return std::nullopt;
      return clamped(bigEndian(bytes, at + 7, 2), bigEndian(bytes, at + 5, 2));
    }
    if (length < 2)
      return std::nullopt;
    at += 2 + length;
  }
  return std::nullopt;
}

std::optional<cv::Size> bmp(const std::string& bytes)
{
  // BITMAPFILEHEADER (14 bytes), then an info header whose width and height are little-endian int32 (height < 0:
  // top-down).
  if (bytes.size() < 26)
    return std::nullopt;
  const std::int64_t width = littleEndian32(bytes, 18), height = littleEndian32(bytes, 22);
  if (width <= 0 || height == 0)
    return std::nullopt;
  return clamped(static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(height < 0 ? -height : height));
}

}  // namespace

std::optional<cv::Size> imageSizeFromHeader(const std::string& bytes)
{
  if (isPng(bytes))
    return png(bytes);
  if (isPnm(bytes))
    return pnm(bytes);
  if (bytes.size() >= 3 && static_cast<unsigned char>(bytes[0]) == 0xFF && static_cast<unsigned char>(bytes[1]) == 0xD8)
    return jpeg(bytes);
  if (bytes.size() >= 2 && bytes[0] == 'B' && bytes[1] == 'M')
    return bmp(bytes);
  return std::nullopt;
}

bool isPng(const std::string& bytes)
{
  return bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0;
}

bool isPnm(const std::string& bytes)
{
  return bytes.size() >= 3 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6' &&
         std::isspace(static_cast<unsigned char>(bytes[2]));
}

void skipPnmSpace(const std::string& bytes, std::size_t& at)
{
  for (;;) {
    while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at])))
      ++at;
    if (at >= bytes.size() || bytes[at] != '#')
      return;
    while (at < bytes.size() && bytes[at] != '\n' && bytes[at] != '\r')
      ++at;
  }
}

bool readPnmNumber(const std::string& bytes, std::size_t& at, std::uint64_t& value)
{
  skipPnmSpace(bytes, at);
  if (at >= bytes.size() || !std::isdigit(static_cast<unsigned char>(bytes[at])))
    return false;
  value = 0;
  for (; at < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[at])); ++at)
    value = std::min<std::uint64_t>(value * 10 + static_cast<std::uint64_t>(bytes[at] - '0'), UINT32_MAX);
  if (at < bytes.size())
    ++at;  // the byte that ended the number
  return true;
}

}  // namespace facade::detail
