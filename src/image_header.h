#pragma once
// The size of an image file from its header alone (private to libfacade; io.h's readImageSize and the readers'
// pixel limit use it): PNG, PBM / PGM / PPM, JPEG and BMP; and the PNM tokens, which image_codec.cpp's reader
// reads the same way.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core/types.hpp>

namespace facade::detail {

/// W×H from the first bytes of an image file, or nullopt for another format or a header cut short or malformed.
/// Sizes that do not fit an int are clamped to INT_MAX (still over any limit).
std::optional<cv::Size> imageSizeFromHeader(const std::string& bytes);

/// Whether \p bytes start with the PNG signature.
bool isPng(const std::string& bytes);

/// Whether \p bytes start as a PBM / PGM / PPM file: "P1".."P6" and a whitespace byte.
bool isPnm(const std::string& bytes);

/// Moves \p at past whitespace and # comments (to the end of their line, \n or \r) of a PBM / PGM / PPM file.
void skipPnmSpace(const std::string& bytes, std::size_t& at);

/// The decimal number at \p at of a PBM / PGM / PPM file, after whitespace and comments, read as OpenCV's PxM
/// decoder reads one: it ends at its first non-digit byte, which is consumed whatever it is (so "699h998997" is 699
/// and 998997); values beyond 2^32 - 1 are clamped to it. False, \p value untouched, when no digit comes first.
bool readPnmNumber(const std::string& bytes, std::size_t& at, std::uint64_t& value);

}  // namespace facade::detail
